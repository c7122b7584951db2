"""ament_python build of heli_mpc_node for colcon; pip users install from the root pyproject."""

from setuptools import setup

PACKAGE = "heli_mpc_node"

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
    description=("Constrained MPC, Kalman estimator, closed-loop study and the MPC node"),
    license="Apache-2.0",
    entry_points={
        "console_scripts": ["heli_mpc_node = heli_mpc_node.node:main"],
    },
)
