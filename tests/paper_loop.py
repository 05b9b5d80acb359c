"""The paper's loop, eq. (10), as the tests use it: orders and sample time read from data/."""

from adaptive_inverse.method.polynomials import tf_polys
from adaptive_inverse.stw.model import paper_model

H = paper_model(normalise_dc=True)
B, A = tf_polys(H)
#: sample time of eq. (10) (s), from data/paper_model.json
DT = float(H.dt)
#: orders of eq. (10): poles n, zeros m
N, M = A.size - 1, B.size - 1
#: size of theta (eq. 13)
Q = N + M + 1
