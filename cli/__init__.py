"""The `partrom` command line: parses, converts units, calls rom or fullmodels, prints."""
