"""The diagram layout shared by the editor and pelea draw (ELK, layered, on nested groups)."""
