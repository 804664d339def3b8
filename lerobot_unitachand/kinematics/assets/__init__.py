"""Data package: the authored Inspire URDF (a package so setuptools ships its ``*.urdf``)."""
