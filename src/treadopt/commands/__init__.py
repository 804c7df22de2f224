"""CLI sub-commands, one module per domain; each defines ``register(app)``.

Shared CLI helpers (JSON output, error handling) live in ``_common``.
"""
