# The vibrated-bed DEM (see README.md here); nothing is built from this folder yet.
