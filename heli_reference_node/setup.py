"""ament_python build of heli_reference_node for colcon; pip users install from the root pyproject."""

from setuptools import setup

PACKAGE = "heli_reference_node"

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
    description=("Piecewise-constant attitude reference generator and its node"),
    license="Apache-2.0",
    entry_points={
        "console_scripts": ["heli_reference_node = heli_reference_node.node:main"],
    },
)
