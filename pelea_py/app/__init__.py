"""The application: a run from the user's terminal — checks before anything starts, the launcher, the session.

Preflight checks a model or PDDL pair with its catalogues; the launcher starts the
topology's nodes as processes and stops every one; the session follows the run
through the observer (trace and timeline) and says its outcome; injection and the
runs folder serve ``pelea inject``/``status`` and the editor.
"""
