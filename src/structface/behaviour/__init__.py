"""The behaviour layer: rules, each a small function of the utterance, that turn speech and an
emotion into a timed AU script, independently of the face (paper section 8)."""
