"""Inverse and forward dynamics of a URDF with wrenches from outside, as Pinocchio computes
them (issue 31 part 3; tests/model/wrenches.test.ts).

    python urdf_wrench.py ROBOT.urdf STATES.json

STATES.json: {"states": [{q, qd, qdd, wrenches: [{frame, force, moment, reference}]}],
"names": [joint names in the states' order], "gravity"?: [gx, gy, gz] (URDF has none: the
robot's, where it is not Pinocchio's default 0 0 -9.81)}. Each wrench, at the origin of the frame named,
is moved to its joint's frame as Pinocchio's fext wants it: LOCAL from the frame's placement
(jMf.act), LOCAL_WORLD_ALIGNED from the world-axes frame at the frame's origin and WORLD from
the world frame (oMi.actInv). Prints per state tau = rnea(q, v, a, fext) and
qdd = aba(q, v, rnea(q, v, a), fext), in the states' joint order; a continuous joint's q as
Pinocchio's cos, sin. Each joint's armature is dynagen's <dynagen:rotor_inertia value> (Pinocchio
does not read that extension; pin_common.py).
"""
import json
import sys

import numpy as np
import pinocchio as pin
from pin_common import configuration, set_rotor_armature

path, states_path = sys.argv[1:]
model = pin.buildModelFromUrdf(path)
data = model.createData()
names = list(model.names)[1:]
set_rotor_armature(model, path)
given = json.load(open(states_path))
order = [given['names'].index(n) for n in names]
if 'gravity' in given:
    model.gravity.linear = np.array(given['gravity'], dtype=float)

results = []
for s in given['states']:
    angles, v, a = (np.array(s[k], dtype=float)[order] for k in ('q', 'qd', 'qdd'))
    q = configuration(model, angles)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for w in s['wrenches']:
        fid = model.getFrameId(w['frame'])
        assert fid < len(model.frames), w['frame']
        frame = model.frames[fid]
        f = pin.Force(np.array(w['force'], dtype=float), np.array(w['moment'], dtype=float))
        ref = w['reference']
        if ref == 'local':
            local = frame.placement.act(f)
        else:
            world = f if ref == 'world' else pin.SE3(np.eye(3), data.oMf[fid].translation).act(f)
            local = data.oMi[frame.parentJoint].actInv(world)
        fext[frame.parentJoint] = fext[frame.parentJoint] + local
    tau = pin.rnea(model, data, q, v, a, fext)
    tau0 = pin.rnea(model, data, q, v, a)
    qdd = pin.aba(model, data, q, v, tau0, fext)
    back = lambda x: [float(x[order.index(k)]) for k in range(len(names))]
    results.append({'tau': back(tau), 'qdd': back(qdd)})
print(json.dumps({'results': results}))
