# The built-in heads as tools/count_faces.py counted them (prepare_s: seconds to
# build and bind each the first time, on the 2-core development machine).
format: structface-faces/1
default: head-5000
faces:
  head-400:
    points: 482
    triangles: 838
    source_key: ec9c51fcc9ed6899c996
    prepare_s: 1
  head-1200:
    points: 1194
    triangles: 2211
    source_key: 63ec03aac1a920fea7d7
    prepare_s: 2
  head-5000:
    points: 10475
    triangles: 15708
    source_key: 63731113959bea7be565
    prepare_s: 7
  head-30000:
    points: 40331
    triangles: 75004
    source_key: 7da86a28067ca5024c8e
    prepare_s: 22
  head-100000:
    points: 116967
    triangles: 227876
    source_key: e88bdacb6962cad9221b
    prepare_s: 57
