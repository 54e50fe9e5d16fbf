# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: head-5000
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: 32bcef1458aed5767b8c
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 900376c8cc0d253e5f27
    prepare_s: 3
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 1b1832cc97e0fdd493ef
    prepare_s: 8
  head-30000:
    points: 40331
    triangles: 75004
    source_key: c6008de70072e79af473
    prepare_s: 26
  head-100000:
    points: 116967
    triangles: 227876
    source_key: 19d3d5c3920c709bd9ab
    prepare_s: 64
