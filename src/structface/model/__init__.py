"""The structural face model: regions, actions, AU catalogue and FACS notation, loaded from data."""
