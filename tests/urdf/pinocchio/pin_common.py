"""What the Pinocchio scripts beside this file share (urdf_tau.py, urdf_frames.py, urdf_wrench.py)."""
import xml.etree.ElementTree as ET

import numpy as np


def set_rotor_armature(model, path):
    """Each joint's armature from dynagen's <dynagen:rotor_inertia value> (Pinocchio does not
    read that extension; it does read <dynamics damping friction>)."""
    rotor = {}
    for j in ET.parse(path).getroot().iter('joint'):
        for e in j:
            if e.tag.endswith('rotor_inertia'):
                rotor[j.get('name')] = float(e.get('value'))
    for k, n in enumerate(list(model.names)[1:]):
        model.armature[model.joints[k + 1].idx_v] = rotor.get(n, 0.0)


def configuration(model, angles):
    """Pinocchio's q from one value per joint (a continuous joint's as its cos, sin)."""
    q = np.zeros(model.nq)
    for j in model.joints[1:]:
        x = angles[j.idx_v]
        q[j.idx_q : j.idx_q + j.nq] = [np.cos(x), np.sin(x)] if j.nq == 2 else [x]
    return q


def in_states_order(vorder):
    """back(x), back_rows(M): a vector, and a matrix's rows and columns, of the model's velocity
    order in the states' order (vorder[k]: the states' index of the model's coordinate k)."""

    def back(x):
        out = np.zeros(len(vorder))
        out[vorder] = x
        return out.tolist()

    def back_rows(M):
        out = np.zeros_like(M)
        out[np.ix_(vorder, vorder)] = M
        return out.tolist()

    return back, back_rows
