"""Reports: a finished session told from its trace (page, timeline) and a model drawn (``pelea draw``)."""
