"""ament_python build of heli_msgs_py for colcon; pip users install from the root pyproject."""

from setuptools import setup

PACKAGE = "heli_msgs_py"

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
        "Message conventions (topics, QoS, numpy to message conversion, validation), recorder, launcher and MCAP tools of the helicopter MPC stack"
    ),
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "heli = heli_msgs_py.cli:main",
            "heli_recorder = heli_msgs_py.recorder:main",
        ],
    },
)
