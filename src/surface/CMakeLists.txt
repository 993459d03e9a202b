# (filled as the folder's sources land)
