import json, sys
# Reference values for a URDF tree (tests/fixtures/urdf/*-tree.*.json), computed once with
# Pinocchio (pip install pin numpy) in dynagen's joint order (the names in JOINTS_JSON, as
# `dynagen import` writes them for a whole tree): RNEA (no joint friction), CRBA, gravity.
import numpy as np
import pinocchio as pin
# usage: ref.py URDF JOINTS_JSON OUT_PREFIX  (JOINTS_JSON: dynagen's joint names in order)
urdf, names_file, prefix = sys.argv[1:4]
names = json.load(open(names_file))
model = pin.buildModelFromUrdf(urdf)
data = model.createData()
print('pinocchio joints', list(model.names)[1:], 'nq', model.nq)
idx = []
for nm in names:
    jid = model.getJointId(nm)
    idx.append(model.joints[jid].idx_q)
n = len(names)
assert model.nq == n and model.nv == n
rng = np.random.default_rng(21)
states, results = [], []
for _ in range(5):
    q = rng.uniform(-1.5, 1.5, n); qd = rng.uniform(-1, 1, n); qdd = rng.uniform(-1, 1, n)
    P = np.zeros(n, dtype=int); P[:] = idx  # dynagen k -> pinocchio index
    def to_pin(x):
        y = np.zeros(n); y[P] = x; return y
    def from_pin(y): return y[P]
    qp, qdp, qddp = to_pin(q), to_pin(qd), to_pin(qdd)
    tau = pin.rnea(model, data, qp, qdp, qddp).copy()
    M = pin.crba(model, data, qp).copy(); M = np.triu(M) + np.triu(M, 1).T
    G = pin.computeGeneralizedGravity(model, data, qp).copy()
    h = pin.rnea(model, data, qp, qdp, np.zeros(n)).copy()
    states.append({'q': q.tolist(), 'qd': qd.tolist(), 'qdd': qdd.tolist()})
    results.append({'tau': from_pin(tau).tolist(), 'M': M[np.ix_(P, P)].tolist(),
                    'G': from_pin(G).tolist(), 'Cqd': from_pin(h - G).tolist()})
json.dump({'states': states}, open(prefix + '.states.json', 'w'), indent=1)
json.dump({'results': results}, open(prefix + '.expected.json', 'w'), indent=1)
