"""The PELEA nodes, one module each, each runnable as ``python -m pelea_py.ros.nodes.NAME``."""
