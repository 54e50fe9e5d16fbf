from structface.cli import entry

entry()
