"""ament_python package ``hybrid_sitl`` (also pip-installable: ``pip install ./nodes``)."""

from setuptools import find_packages, setup

PACKAGE = "hybrid_sitl"
NODES = ("sim_clock", "oxidiser_feed", "motor", "vehicle", "acs_controller", "flight_computer",
         "bag_recorder", "component_node", "bag_player", "container", "mavlink_bridge")

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, f"{PACKAGE}.*"]),
    package_data={PACKAGE: ["data/*.xml", "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy", "scipy", "pyyaml"],
    zip_safe=False,
    maintainer="hybrid-sitl developers",
    maintainer_email="dev@hybrid-sitl.org",
    description="Software-in-the-loop simulator for hybrid rockets on ROS 2",
    license="Apache-2.0",
    python_requires=">=3.11",
    entry_points={
        "console_scripts": [f"{n} = {PACKAGE}.nodes.{n}:main" for n in NODES]
        + ["hybrid-sitl = hybrid_sitl.cli:main"],
    },
)
