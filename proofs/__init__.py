"""Machine-checked certificates, one module per statement id (``lemma-1`` … ``theorem-1``).

Empty so far: no statement has a certificate yet, and none is claimed. Each module will state its hypotheses
and list its checked steps (polynomial identities, explicit inverses, pivot arguments).
"""
