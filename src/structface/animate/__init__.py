"""The animation layer: AU scripts, keyframes, region dynamics, smoothing, in-betweening."""
