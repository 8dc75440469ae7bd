"""Machine-checked certificates, one module per statement id."""
