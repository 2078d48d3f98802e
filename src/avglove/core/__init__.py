"""Model data: parameters, masses-and-links models and their assembly."""
