"""Layer cli: command lines only (the sweep's, the reference pages' generator); analysis/__main__.py maps each
command of `python3 -m analysis` to its module. Nothing imports this layer."""
