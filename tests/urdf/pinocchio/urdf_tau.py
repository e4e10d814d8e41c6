"""The torques of a URDF as Pinocchio loads it (the write-back test, tests/urdf/urdf-writeback.test.ts).

    python urdf_tau.py ROBOT.urdf STATES.json [LOCKED_JOINT ...]

Loads ROBOT.urdf with pinocchio.buildModelFromUrdf (the joints named LOCKED_JOINT locked at 0
by buildReducedModel), sets each joint's armature from dynagen's <dynagen:rotor_inertia value>
(Pinocchio does not read that extension; it does read <dynamics damping friction>), and prints
{"names": [...], "damping": [...], "friction": [...], "tau": [[...] per state]} with
tau = rnea(q, v, a) (armature included) + damping * v + friction * sign(v), q, v, a from the
states' q, qd, qdd in the model's joint order (a continuous joint's q as Pinocchio's cos, sin),
or, where STATES.json has "names" (joint names in the states' order: Pinocchio numbers a tree's
joints in its own order), in that order, and tau printed in it too.
"""
import json
import sys

import numpy as np
import pinocchio as pin
from pin_common import configuration, set_rotor_armature

path, states_path, *locked = sys.argv[1:]
model = pin.buildModelFromUrdf(path)
if locked:
    ids = [model.getJointId(n) for n in locked]
    model = pin.buildReducedModel(model, ids, pin.neutral(model))
data = model.createData()
names = list(model.names)[1:]
set_rotor_armature(model, path)
damping = np.array(model.damping)
friction = np.array(model.upperDryFrictionLimit)
given = json.load(open(states_path))
# the states' index of each of the model's velocity coordinates
order = [given['names'].index(n) for n in names] if 'names' in given else list(range(len(names)))
out = []
for s in given['states']:
    angles, v, a = (np.array(s[k], dtype=float)[order] for k in ('q', 'qd', 'qdd'))
    q = configuration(model, angles)
    tau = pin.rnea(model, data, q, v, a) + damping * v + friction * np.sign(v)
    back = np.zeros(len(names))
    back[order] = tau
    out.append(back.tolist())
if 'names' in given:
    names = given['names']
print(json.dumps({'names': names, 'damping': damping.tolist(), 'friction': friction.tolist(), 'tau': out}))
