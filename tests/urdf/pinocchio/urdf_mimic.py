"""A URDF with <mimic> joints as Pinocchio computes it (issue 33; tests/model/coupling.test.ts).

    python urdf_mimic.py ROBOT.urdf STATES.json

Loads ROBOT.urdf with buildModelFromUrdf(path, mimic=True): a mimicking joint follows its
joint (JointModelMimic) and the model's coordinates are the independent joints'. STATES.json:
{"names": [the independent joints' names in the states' order], "gravity"?: [gx, gy, gz],
"states": [{q, qd, qdd}]}, one value per independent joint (a continuous joint's as an angle).
Prints per state, in the states' order: rnea, crba (both triangles), nle and the generalized
gravity. Armature from dynagen's <dynagen:rotor_inertia> (pin_common.py).
"""
import json
import sys

import numpy as np
import pinocchio as pin
from pin_common import set_rotor_armature

path, states_path = sys.argv[1:]
model = pin.buildModelFromUrdf(path, mimic=True)
data = model.createData()
set_rotor_armature(model, path)
given = json.load(open(states_path))
if 'gravity' in given:
    model.gravity.linear = np.array(given['gravity'], dtype=float)
# the independent joints, in the model's velocity order
independent = [(n, j) for n, j in zip(list(model.names)[1:], model.joints[1:]) if j.nv > 0]
names = [n for n, _ in independent]
assert sorted(names) == sorted(given['names']), (names, given['names'])
order = [given['names'].index(n) for n, _ in independent]


def configuration(angles):
    q = np.zeros(model.nq)
    for k, (_, j) in enumerate(independent):
        x = angles[order[k]]
        q[j.idx_q : j.idx_q + j.nq] = [np.cos(x), np.sin(x)] if j.nq == 2 else [x]
    return q


def back(x):
    out = np.zeros(len(names))
    out[order] = x
    return out.tolist()


def back_rows(M):
    out = np.zeros_like(M)
    out[np.ix_(order, order)] = M
    return out.tolist()


results = []
for s in given['states']:
    q = configuration(np.array(s['q'], dtype=float))
    v, a = (np.array(s[k], dtype=float)[order] for k in ('qd', 'qdd'))
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T
    results.append(
        {
            'rnea': back(pin.rnea(model, data, q, v, a)),
            'crba': back_rows(M),
            'nle': back(pin.nonLinearEffects(model, data, q, v)),
            'g': back(pin.computeGeneralizedGravity(model, data, q)),
        }
    )
print(json.dumps({'names': names, 'results': results}))
