"""A floating-base URDF's dynamics as Pinocchio computes them (issue 32;
tests/model/floating-base.test.ts).

    python urdf_floating.py ROBOT.urdf STATES.json

Loads ROBOT.urdf with buildModelFromUrdf(path, JointModelFreeFlyer()). STATES.json:
{"names": [joint names in the states' order], "gravity"?: [gx, gy, gz], "states": [{q, qd, qdd,
tau}]} with q = [x y z qx qy qz qw, one value per joint] (a continuous joint's as an angle,
made Pinocchio's cos, sin here) and qd, qdd, tau of 6 + n (the base's v, ω in its axes first).
Prints per state, in the states' order: rnea, crba (both triangles), nle, the generalized
gravity, aba(q, v, tau), and ccrba's Ag, hg, com, mass and Ig (its rotational block),
dccrba's dAg @ v, integrate(q, 0.1 v), and computeRNEADerivatives(q, v, a) and
computeABADerivatives(q, v, tau) (rows and columns in the states' order). Armature from dynagen's <dynagen:rotor_inertia> (pin_common.py).
"""
import json
import sys

import numpy as np
import pinocchio as pin
from pin_common import in_states_order, set_rotor_armature

path, states_path = sys.argv[1:]
model = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
data = model.createData()
names = list(model.names)[2:]  # universe, root_joint, then the joints
set_rotor_armature(model, path)
given = json.load(open(states_path))
if 'gravity' in given:
    model.gravity.linear = np.array(given['gravity'], dtype=float)
n = len(names)
# the states' index of each of the model's joint velocity coordinates
order = [given['names'].index(x) for x in names]
vorder = list(range(6)) + [6 + k for k in order]


def configuration(s):
    q = np.zeros(model.nq)
    q[:7] = s['q'][:7]
    angles = np.array(s['q'][7:], dtype=float)[order]
    for j in model.joints[2:]:
        x = angles[j.idx_v - 6]
        q[j.idx_q : j.idx_q + j.nq] = [np.cos(x), np.sin(x)] if j.nq == 2 else [x]
    return q


back, back_rows = in_states_order(vorder)


def back_cols(A):
    out = np.zeros_like(A)
    out[:, vorder] = A
    return out.tolist()


results = []
for s in given['states']:
    q = configuration(s)
    v, a, tau = (np.array(s[k], dtype=float)[vorder] for k in ('qd', 'qdd', 'tau'))
    r = {}
    r['rnea'] = back(pin.rnea(model, data, q, v, a))
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T
    r['crba'] = back_rows(M)
    r['nle'] = back(pin.nonLinearEffects(model, data, q, v))
    r['g'] = back(pin.computeGeneralizedGravity(model, data, q))
    r['aba'] = back(pin.aba(model, data, q, v, tau))
    Ag = pin.ccrba(model, data, q, v).copy()
    r['Ag'] = back_cols(Ag)
    r['hg'] = data.hg.vector.tolist()
    r['com'] = data.com[0].tolist()
    r['mass'] = float(pin.computeTotalMass(model))
    r['Ig'] = data.Ig.inertia.tolist()
    pin.dccrba(model, data, q, v)
    r['dAg_v'] = (data.dAg @ v).tolist()
    # q ⊕ 0.1 v on the configuration's group, back in the states' order (joint angles)
    qi = pin.integrate(model, q, 0.1 * v)
    angles = [np.arctan2(qi[j.idx_q + 1], qi[j.idx_q]) if j.nq == 2 else qi[j.idx_q] for j in model.joints[2:]]
    r['integrate'] = list(qi[:7]) + np.array(angles)[np.argsort(order)].tolist()
    # the derivatives in the tangent space (dynagen's without friction: the test strips it)
    dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
    r['dtau_dq'] = back_rows(np.array(dq))
    r['dtau_dv'] = back_rows(np.array(dv))
    aq, av, Minv = pin.computeABADerivatives(model, data, q, v, tau)
    Minv = np.triu(Minv) + np.triu(Minv, 1).T
    r['dqdd_dq'] = back_rows(np.array(aq))
    r['dqdd_dv'] = back_rows(np.array(av))
    r['Minv'] = back_rows(Minv)
    results.append(r)
print(json.dumps({'names': names, 'results': results}))
