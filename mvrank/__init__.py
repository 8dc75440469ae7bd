"""mvrank."""
