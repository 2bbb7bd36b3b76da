# nusselt::hemisphere — spherical polygons seen from x, clipping, visibility, form factors.
# (Being built up in issue #3; for now: form factors and solid angles of spherical polygons.)
