"""A URDF with <mimic> joints as Pinocchio computes it (issue 33; tests/model/coupling.test.ts).

    python urdf_mimic.py ROBOT.urdf STATES.json

Loads ROBOT.urdf with buildModelFromUrdf(path, mimic=True): a mimicking joint follows its
joint (JointModelMimic) and the model's coordinates are the independent joints'. STATES.json:
{"names": [the independent joints' names in the states' order], "gravity"?: [gx, gy, gz],
"states": [{q, qd, qdd}]}, one value per independent joint (a continuous joint's as an angle);
with "floating": true the root is a free-flyer (buildModelFromUrdf(path, JointModelFreeFlyer(),
mimic=True)) and q, qd, qdd start with its 7 and 6 (x y z qx qy qz qw; v, w in its axes).
Prints per state, in the states' order: rnea, crba (both triangles), nle and the generalized
gravity (a free-flyer's rows first). Armature from dynagen's <dynagen:rotor_inertia>
(pin_common.py).
"""
import json
import sys

import numpy as np
import pinocchio as pin
from pin_common import in_states_order, set_rotor_armature

path, states_path = sys.argv[1:]
given = json.load(open(states_path))
floating = bool(given.get('floating'))
model = (
    pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer(), mimic=True)
    if floating
    else pin.buildModelFromUrdf(path, mimic=True)
)
data = model.createData()
set_rotor_armature(model, path)
lead_q, lead_v = (7, 6) if floating else (0, 0)
if 'gravity' in given:
    model.gravity.linear = np.array(given['gravity'], dtype=float)
# the independent joints, in the model's velocity order
first = 2 if floating else 1  # universe (and the root joint)
independent = [
    (n, j) for n, j in zip(list(model.names)[first:], model.joints[first:]) if j.nv > 0
]
names = [n for n, _ in independent]
assert sorted(names) == sorted(given['names']), (names, given['names'])
order = [given['names'].index(n) for n, _ in independent]
# the states' index of each of the model's velocity coordinates
vorder = list(range(lead_v)) + [lead_v + k for k in order]


def configuration(values):
    q = np.zeros(model.nq)
    q[:lead_q] = values[:lead_q]
    angles = values[lead_q:]
    for k, (_, j) in enumerate(independent):
        x = angles[order[k]]
        q[j.idx_q : j.idx_q + j.nq] = [np.cos(x), np.sin(x)] if j.nq == 2 else [x]
    return q


back, back_rows = in_states_order(vorder)


results = []
for s in given['states']:
    q = configuration(np.array(s['q'], dtype=float))
    v, a = (np.array(s[k], dtype=float)[vorder] for k in ('qd', 'qdd'))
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
