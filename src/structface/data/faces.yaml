# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: head-5000
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 126367beb8e14619079a
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 8d47b99816a56403b81a
    prepare_s: 1
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 55367a10159b3cf1e3d8
    prepare_s: 3
  head-30000:
    points: 40331
    triangles: 75004
    source_key: c3ce4ba931afa5376347
    prepare_s: 10
  head-100000:
    points: 116967
    triangles: 227876
    source_key: 59be5c6504a3e463b767
    prepare_s: 28
