"""Layer 5, the figures: data in, matplotlib ``Figure`` out (numbered as in the paper).

Modules
-------
figures          every figure of the paper and of the studies
inverse_figures  Fig. S7, the NMP inverses compared
"""
