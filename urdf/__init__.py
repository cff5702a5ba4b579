"""The shipped robots: planar URDFs and their TOML sidecars (package data, by ``biped_gaits.robot.paper_robots``)."""
