# A small stimulus set: `structface batch examples/stimuli.yaml -o stimuli/`
format: structface-batch/1
seed: 0
faces: [person]
expressions:
  - {name: neutral, facs: "0"}
  - {name: surprise, facs: 1+2+5B+26}
  - {name: anger, facs: 4+5+7+23}
  - {name: happiness, emotion: happiness}
  - {name: sadness, emotion: sadness}
  - {name: smile-and-blink, script: smile-and-blink.json}
intensities: {from: 0.5, to: 1.0, steps: 2}
views: [front, three-quarter]
sizes: [256x256]
formats: [png, obj, mp4]
