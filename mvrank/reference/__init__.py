"""Reference checks for other implementations (Wycheproof-style): the corpus of test vectors (`corpus`), the
calling protocol (`protocol`), the judge (`judge`), the runner (`runner`), the exact reference target
(`reference`) and the library adapters (`targets`)."""
