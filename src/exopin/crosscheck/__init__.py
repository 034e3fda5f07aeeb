"""Cross-checks of exopin's dynamics against other engines (one loader file per engine)."""
