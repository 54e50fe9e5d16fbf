"""The structface studio: a local web page to pose, inspect and play faces."""
