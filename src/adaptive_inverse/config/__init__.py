"""Layer 1, the configuration: what the DAG imports to name jobs and hash their params.

Standard library and yaml only, no numpy (a test walks the imports): building the DAG
must not pay for the numerical stack.

Modules
-------
defaults      the one source of every default: the config schema's ``default:`` values
schema_text   how a schema node's allowed values read in words (messages, docs)
variants      the seek variants and the config sections each reads
params        what each step of the study reads from the config
config_docs   ``config/README.md`` written from the schema
version       the package's version and the checkout's git commit
workflow_env  the jobs' ``PYTHONPATH`` and the import-graph walker behind ``src()``
"""
