"""sherd for Python: numpy in, numpy out.

Segments a scanned fragment (V: (n, 3) float32/float64, F: (m, 3) integers)
into faces, labels each face original or fracture and extracts the edge
lines, with the same library calls, parameters and labels as `sherd segment`.

    import sherd
    V, F = sherd.read("fragment.ply")
    result = sherd.segment(V, F, beta=5.0, roughness_threshold="auto")
    result.segment, result.fracture, result.edge, result.roughness  # per vertex
    result.faces, result.lines, result.thresholds, result.warnings, result.timings

    prepared = sherd.prepare(V, F)          # once
    for tau in (0.3, 0.4, 0.5):
        prepared.segment(tau=tau)           # many parameter sets

Keyword parameters are the CLI flags with '_' for '-' (sherd.defaults()
lists them); array problems raise ValueError (in the readers' words, the
arrays being cleaned and re-centred as a file is), unknown keywords
TypeError, a file that cannot be read OSError.
"""
from ._sherd import (Prepared, Result, __version__, defaults, evaluate, prepare, read, segment, synth,
                     write_result)

__all__ = ["Prepared", "Result", "__version__", "defaults", "evaluate", "prepare", "read", "segment", "synth",
           "write_result"]
