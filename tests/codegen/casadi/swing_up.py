"""A 2R arm swung up under torque limits with CasADi's Opti and IPOPT, on the dynagen
CasADi module of examples/planar-2r.json (issue 22 part 2), then checked against the
generated dynamics: the standard-library Python module of the same robot (--lang python)
integrates the solution's torques by the same RK4 steps, and must land on the solution's
states; the torques stay within their limits.

usage: python swing_up.py  (the directory holds planar_casadi.py and planar_plain.py)
prints one JSON object.
"""
import json
import math

import casadi as ca

import planar_casadi as dyn
import planar_plain as plain

KNOTS = 50
T = 3.0
LIMIT = (12.0, 6.0)  # below what holding the arm out takes: the optimum swings, on its limits
P = [9.81, 1.0, 0.8, 2.0, 1.5]  # g, l1, l2, m1, m2 in PARAM_NAMES order
assert dyn.PARAM_NAMES == ("g", "l1", "l2", "m1", "m2"), dyn.PARAM_NAMES

fd = dyn.functions()["fd"]
h = T / KNOTS


def f(x, u):
    qdd = fd(q=x[0:2], qd=x[2:4], tau=u, p=P)["qdd"]
    return ca.vertcat(x[2:4], qdd)


def rk4(x, u, f):
    k1 = f(x, u)
    k2 = f(x + h / 2 * k1, u)
    k3 = f(x + h / 2 * k2, u)
    k4 = f(x + h * k3, u)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


opti = ca.Opti()
X = opti.variable(4, KNOTS + 1)
U = opti.variable(2, KNOTS)
opti.minimize(h * ca.sumsqr(U))
opti.subject_to(X[:, 0] == ca.DM([-math.pi / 2, 0, 0, 0]))
opti.subject_to(X[:, KNOTS] == ca.DM([math.pi / 2, 0, 0, 0]))
for k in range(KNOTS):
    opti.subject_to(X[:, k + 1] == rk4(X[:, k], U[:, k], f))
    opti.subject_to(opti.bounded(-LIMIT[0], U[0, k], LIMIT[0]))
    opti.subject_to(opti.bounded(-LIMIT[1], U[1, k], LIMIT[1]))
# a first guess that turns the first joint through the half turn
for k in range(KNOTS + 1):
    opti.set_initial(X[0, k], -math.pi / 2 + math.pi * k / KNOTS)
opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "max_iter": 500, "tol": 1e-10})
sol = opti.solve()
x = sol.value(X)
u = sol.value(U)

# the generated dynamics (plain Python), the same RK4 steps, the solution's torques
def f_plain(s, tau):
    qdd = plain.fd(s[0:2], s[2:4], tau, P)
    return [s[2], s[3], qdd[0], qdd[1]]


def add(a, b, c=1.0):
    return [ai + c * bi for ai, bi in zip(a, b)]


s = [x[i][0] for i in range(4)]
worst = 0.0
for k in range(KNOTS):
    tau = [u[0][k], u[1][k]]
    k1 = f_plain(s, tau)
    k2 = f_plain(add(s, k1, h / 2), tau)
    k3 = f_plain(add(s, k2, h / 2), tau)
    k4 = f_plain(add(s, k3, h), tau)
    s = [s[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(4)]
    worst = max(worst, max(abs(s[i] - x[i][k + 1]) for i in range(4)))

print(
    json.dumps(
        {
            "status": sol.stats()["return_status"],
            "final": [x[i][KNOTS] for i in range(4)],
            "maxTau": [max(abs(v) for v in u[0]), max(abs(v) for v in u[1])],
            "limit": LIMIT,
            "dynamicsError": worst,
            "cost": float(sol.value(h * ca.sumsqr(U))),
        }
    )
)
