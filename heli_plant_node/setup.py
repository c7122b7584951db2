"""ament_python build of heli_plant_node for colcon; pip users install from the root pyproject."""

from setuptools import setup

PACKAGE = "heli_plant_node"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=[PACKAGE],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    description=(
        "Physics-based 41-state Puma SA 330 helicopter model (trim, linearisation, simulation) and the plant node"
    ),
    license="Apache-2.0",
    entry_points={
        "console_scripts": ["heli_plant_node = heli_plant_node.node:main"],
    },
)
