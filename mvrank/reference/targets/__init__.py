"""Adapters that map a library's conventions to the protocol of `mvrank.reference.protocol`: `opencv`,
`pycolmap`, `poselib`. Each imports its library at import time (ImportError when it is absent)."""
