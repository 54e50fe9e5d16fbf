"""Speech front ends: an utterance as phonemes, words, stress, F0, accents, pauses and audio."""
