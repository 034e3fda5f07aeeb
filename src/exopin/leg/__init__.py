"""The leg: designs in the paper's symbols, the friction law, variants, the URDF generator and the model."""
