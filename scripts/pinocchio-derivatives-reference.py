"""Reference derivatives for the fixture URDFs (tests/fixtures/urdf/*.derivatives.json),
computed once with Pinocchio (pip install pin numpy; Pinocchio 4.1 made the committed files)
at the states of the existing <name>.states.json, in dynagen's joint order:

  tau                     rnea(q, qd, qdd) (no joint friction: Pinocchio has none)
  dtau_dq, dtau_dqd       computeRNEADerivatives(q, qd, qdd)
  dqdd_dq, dqdd_dqd, Minv computeABADerivatives(q, qd, tau) at that tau (so qdd = fd(tau))

usage: python scripts/pinocchio-derivatives-reference.py NAMES_JSON
  NAMES_JSON maps each case to dynagen's joint names in order (scripts/fixture-joint-names.ts
  writes it; a chain's import names none, and its order is Pinocchio's, root to tip): {"ur5": [...], "panda": [...], "panda-tree": [...], "dual-panda-tree": [...]}
"""
import json
import sys

import numpy as np
import pinocchio as pin

DIR = "tests/fixtures/urdf/"
CASES = [
    # name, URDF, states, joints locked at 0 (not on the chain)
    ("ur5", "ur5_robot.urdf", "ur5.states.json", []),
    ("panda", "panda.urdf", "panda.states.json", ["panda_finger_joint1", "panda_finger_joint2"]),
    ("panda-tree", "panda.urdf", "panda-tree.states.json", []),
    ("dual-panda-tree", "dual-panda.urdf", "dual-panda-tree.states.json", []),
]
names = json.load(open(sys.argv[1]))
for name, urdf, states_file, locked in CASES:
    model = pin.buildModelFromUrdf(DIR + urdf)
    if locked:
        ids = [model.getJointId(j) for j in locked]
        model = pin.buildReducedModel(model, ids, pin.neutral(model))
    data = model.createData()
    # a chain's joints are in the same order in both (root to tip); a tree's by name
    known = [j for j in names[name] if j]
    order = (
        [model.joints[model.getJointId(j)].idx_q for j in known]
        if len(known) == len(names[name])
        else list(range(len(names[name])))
    )
    n = len(order)
    assert model.nq == n and model.nv == n, (name, model.nq, n)
    P = np.array(order)

    def to_pin(x):
        y = np.zeros(n)
        y[P] = x
        return y

    sub = lambda A: A[np.ix_(P, P)].tolist()
    results = []
    for s in json.load(open(DIR + states_file))["states"]:
        q, qd, qdd = (to_pin(np.array(s[k])) for k in ("q", "qd", "qdd"))
        tau = pin.rnea(model, data, q, qd, qdd).copy()
        dq, dv, _ = (x.copy() for x in pin.computeRNEADerivatives(model, data, q, qd, qdd))
        ddq, ddv, Minv = (x.copy() for x in pin.computeABADerivatives(model, data, q, qd, tau))
        Minv = np.triu(Minv) + np.triu(Minv, 1).T
        results.append(
            {
                "tau": tau[P].tolist(),
                "dtau_dq": sub(dq),
                "dtau_dqd": sub(dv),
                "dqdd_dq": sub(ddq),
                "dqdd_dqd": sub(ddv),
                "Minv": sub(Minv),
            }
        )
    json.dump({"results": results}, open(DIR + name + ".derivatives.json", "w"), indent=1)
    print(name, n, "joints,", len(results), "states")
