"""Writes the fully symbolic example robots in examples/ (run once; the JSON is committed).

The small hand-made examples (stanford-1988, planar, SCARA, ...) are written by hand;
this script makes the large fully symbolic ones whose every parameter is a symbol.
"""
import json, math, os

HERE = os.path.join(os.path.dirname(__file__), '..', 'examples')

def full_link(i, typ, theta, d, a, alpha, values, mass, com, diag, Ia=None):
    s = str(i)
    link = {"type": typ, "theta": theta, "d": d, "a": a, "alpha": alpha,
            "mass": "m" + s, "com": ["rx" + s, "ry" + s, "rz" + s],
            "inertia": {"xx": "Ixx" + s, "yy": "Iyy" + s, "zz": "Izz" + s,
                        "xy": "Ixy" + s, "xz": "Ixz" + s, "yz": "Iyz" + s}}
    values.update({"m" + s: mass, "rx" + s: com[0], "ry" + s: com[1], "rz" + s: com[2],
                   "Ixx" + s: diag[0], "Iyy" + s: diag[1], "Izz" + s: diag[2],
                   "Ixy" + s: round(diag[0] * 0.01, 6), "Ixz" + s: round(-diag[1] * 0.02, 6),
                   "Iyz" + s: round(diag[2] * 0.015, 6)})
    if Ia is not None:
        link["Ia"] = "Ia" + s
        values["Ia" + s] = Ia
    return link

def write(name, robot):
    with open(os.path.join(HERE, name), 'w') as f:
        json.dump(robot, f, indent=2)
        f.write('\n')

# PUMA 560 (Armstrong / Corke), every length and inertial parameter a symbol, full tensors.
v = {"g": 9.81, "d1": 0.67183, "a2": 0.4318, "d3": 0.15005, "a3": 0.0203, "d4": 0.4318}
puma = [
    ("R", "0", "d1", "0", "pi/2", 2.0, [0, 0, 0], [0.35, 0.35, 0.35], 0.784),
    ("R", "0", "0", "a2", "0", 17.4, [-0.3638, 0.006, 0.2275], [0.13, 0.524, 0.539], 2.325),
    ("R", "0", "d3", "a3", "-pi/2", 4.8, [-0.0203, -0.0141, 0.07], [0.066, 0.086, 0.0125], 0.577),
    ("R", "0", "d4", "0", "pi/2", 0.82, [0, 0.019, 0], [0.0018, 0.0013, 0.0018], 0.191),
    ("R", "0", "0", "0", "-pi/2", 0.34, [0, 0, 0], [0.0003, 0.0004, 0.0003], 0.171),
    ("R", "0", "0", "0", "0", 0.09, [0, 0, 0.032], [0.00015, 0.00015, 0.00004], 0.194),
]
links = [full_link(i + 1, t, th, d, a, al, v, m, c, I, Ia) for i, (t, th, d, a, al, m, c, I, Ia) in enumerate(puma)]
write("puma560-symbolic.json", {"name": "PUMA 560, fully symbolic (full inertia tensors)", "convention": "standard",
      "inertiaFrame": "com", "gravity": ["0", "0", "-g"], "links": links, "values": v})

# A 7-joint arm with the Franka Panda's kinematics (modified DH), fully symbolic.
v = {"g": 9.81, "d1": 0.333, "d3": 0.316, "a4": 0.0825, "a5": -0.0825, "d5": 0.384, "a7": 0.088}
panda = [
    ("R", "0", "d1", "0", "0", 4.97, [0.0039, 0.0021, -0.0476], [0.7034, 0.7066, 0.0091]),
    ("R", "0", "0", "0", "-pi/2", 0.646, [-0.0031, -0.0287, 0.0035], [0.0079, 0.0281, 0.0259]),
    ("R", "0", "d3", "0", "pi/2", 3.229, [0.0275, 0.0393, -0.0665], [0.0372, 0.0361, 0.0108]),
    ("R", "0", "0", "a4", "pi/2", 3.588, [-0.0532, 0.1044, 0.0275], [0.0259, 0.0196, 0.0283]),
    ("R", "0", "d5", "a5", "-pi/2", 1.226, [-0.0119, 0.0417, -0.0384], [0.0355, 0.0294, 0.0086]),
    ("R", "0", "0", "0", "pi/2", 1.666, [0.0601, -0.0141, -0.0105], [0.002, 0.0043, 0.0054]),
    ("R", "0", "0", "a7", "pi/2", 0.735, [0.0105, -0.0043, 0.0617], [0.0125, 0.01, 0.0048]),
]
links = [full_link(i + 1, t, th, d, a, al, v, m, c, I) for i, (t, th, d, a, al, m, c, I) in enumerate(panda)]
write("panda7-symbolic.json", {"name": "7-joint arm (Franka Panda kinematics, modified DH), fully symbolic",
      "convention": "modified", "inertiaFrame": "com", "gravity": ["0", "0", "-g"], "links": links, "values": v})

# The Stanford arm, all six joints (R R P R R R), fully symbolic.
v = {"g": 9.81, "d2": 0.154, "d6": 0.263}
stan = [
    ("R", "0", "0", "0", "-pi/2", 9.29, [0, 0.0175, -0.1105], [0.276, 0.255, 0.071]),
    ("R", "0", "d2", "0", "pi/2", 5.01, [0, -1.054, 0], [0.108, 0.018, 0.1]),
    ("P", "0", "0", "0", "0", 4.25, [0, 0, -6.447], [2.51, 2.51, 0.006]),
    ("R", "0", "0", "0", "-pi/2", 1.08, [0, 0.092, -0.054], [0.002, 0.001, 0.001]),
    ("R", "0", "0", "0", "pi/2", 0.63, [0, 0, 0.566], [0.003, 0.003, 0.0004]),
    ("R", "0", "d6", "0", "0", 0.51, [0, 0, 1.554], [0.013, 0.013, 0.0003]),
]
links = [full_link(i + 1, t, th, d, a, al, v, m, c, I) for i, (t, th, d, a, al, m, c, I) in enumerate(stan)]
write("stanford6-symbolic.json", {"name": "Stanford arm, six joints (spherical arm with wrist), fully symbolic",
      "convention": "standard", "inertiaFrame": "com", "gravity": ["0", "0", "-g"], "links": links, "values": v})
