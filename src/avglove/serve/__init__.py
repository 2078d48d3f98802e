"""The interactive glove designer served by ``avglove serve``."""
