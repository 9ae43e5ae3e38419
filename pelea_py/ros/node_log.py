"""A node's log lines through rcutils, as rclpy writes them, without rclpy's search for the caller.

rclpy's ``RcutilsLogger.info`` finds the line that called it with
``inspect.getframeinfo``, which looks the caller's module up among every loaded
module: slow in a node that has loaded unified-planning (well over a thousand
modules), and on the way of the next message — a log line after each plan or
event cost the reaction more than a DDS hop (docs/performance.md). This logger hands rcutils the same
fields (severity, logger name, message, function, file, line) from the caller's
frame, so the lines read exactly as before (``[INFO] [time] [node]: message``)
and go where rclpy's go (the console the launcher captures, ROS's log files).
"""

from __future__ import annotations

import os
import sys

from rclpy.impl.implementation_singleton import rclpy_implementation as _rcutils
from rclpy.impl.logging_severity import LoggingSeverity


class NodeLog:
    """``info``/``warning``/``error`` for one logger name; ``once=True`` logs a call site's first line only."""

    def __init__(self, name: str) -> None:
        self.name = name
        self._said_once: set[tuple[str, int]] = set()

    def info(self, message: str, once: bool = False) -> None:
        self._log(LoggingSeverity.INFO, message, once)

    def warning(self, message: str, once: bool = False) -> None:
        self._log(LoggingSeverity.WARN, message, once)

    def error(self, message: str, once: bool = False) -> None:
        self._log(LoggingSeverity.ERROR, message, once)

    def _log(self, severity: LoggingSeverity, message: str, once: bool) -> None:
        if not _rcutils.rclpy_logging_logger_is_enabled_for(self.name, severity):
            return
        caller = sys._getframe(2)  # the line that called info/warning/error
        code = caller.f_code
        if once:
            site = (code.co_filename, caller.f_lineno)
            if site in self._said_once:
                return
            self._said_once.add(site)
        _rcutils.rclpy_logging_rcutils_log(severity, self.name, message, code.co_name, os.path.abspath(code.co_filename),
                                           caller.f_lineno)
