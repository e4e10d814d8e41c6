"""Frames of a URDF as Pinocchio computes them (issue 31; tests/model/frames.test.ts).

    python urdf_frames.py ROBOT.urdf STATES.json FRAME [FRAME ...]

STATES.json: {"states": [{q, qd}], "names": [joint names in the states' order]}. For each
state prints, per frame, oMf (4 x 4, framesForwardKinematics), getFrameJacobian in LOCAL,
WORLD and LOCAL_WORLD_ALIGNED (6 x n, linear rows first), getFrameClassicalAcceleration in
LOCAL_WORLD_ALIGNED after forwardKinematics(q, v, 0); Lambda = (J M^-1 J^T)^-1 with the LOCAL J
and LambdaPosition with the linear rows of the LOCAL_WORLD_ALIGNED J, from Pinocchio's crba M
(null where J M^-1 J^T's smallest eigenvalue is below 1e-10 of its largest); and centerOfMass,
jacobianCenterOfMass.
Columns and rows in the states' joint order; a continuous joint's q as Pinocchio's cos, sin.
"""
import json
import sys

import numpy as np
import pinocchio as pin
from pin_common import configuration

path, states_path, *frames = sys.argv[1:]
model = pin.buildModelFromUrdf(path)
data = model.createData()
names = list(model.names)[1:]
given = json.load(open(states_path))
order = [given['names'].index(n) for n in names]
REFS = {'local': pin.LOCAL, 'world': pin.WORLD, 'local_world_aligned': pin.LOCAL_WORLD_ALIGNED}


def columns(J):
    out = np.zeros_like(J)
    out[:, order] = J
    return out.tolist()


results = []
for s in given['states']:
    angles, v = (np.array(s[k], dtype=float)[order] for k in ('q', 'qd'))
    q = configuration(model, angles)
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    pin.computeJointJacobians(model, data, q)
    M = pin.crba(model, data, q)
    M = np.triu(M) + np.triu(M, 1).T
    Minv = np.linalg.inv(M)

    def inertia(J):
        A = J @ Minv @ J.T
        e = np.linalg.eigvalsh(A)
        return np.linalg.inv(A)[:, :].tolist() if e[0] > 1e-10 * abs(e).max() else None

    out = {'frames': {}}
    for f in frames:
        fid = model.getFrameId(f)
        assert fid < len(model.frames), f
        out['frames'][f] = {
            'pose': data.oMf[fid].homogeneous.tolist(),
            'J': {k: columns(pin.getFrameJacobian(model, data, fid, r)) for k, r in REFS.items()},
            'drift': pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector.tolist(),
            'Lambda': inertia(pin.getFrameJacobian(model, data, fid, pin.LOCAL)),
            'LambdaPosition': inertia(pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]),
        }
    out['com'] = pin.centerOfMass(model, data, q).tolist()
    out['Jcom'] = columns(pin.jacobianCenterOfMass(model, data, q))
    results.append(out)
print(json.dumps({'results': results}))
