/**
 * What the benchmarks that time Pinocchio's C++ beside the generated C share (frames.ts,
 * floating.ts): a Python script that turns Pinocchio's own reading of a URDF into C++ building
 * the same pinocchio::Model (so the bench needs no URDF parser library), the timing macro, and
 * the compile against the headers and libraries of the `pin` wheel that DYNAGEN_PYTHON (or
 * python3) imports.
 */
import { execFileSync, spawnSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

export interface ModelOptions {
  /** a free-flyer root joint (buildModelFromUrdf(path, JointModelFreeFlyer())) */
  readonly freeFlyer?: boolean;
  /** joints locked at 0 (buildReducedModel) */
  readonly lock?: readonly string[];
  /** an operational frame to add by name */
  readonly frame?: string;
}

/** The script: prints model.hpp (`inline pinocchio::Model robotModel()`) and `// prefix DIR`. */
function modelScript(o: ModelOptions): string {
  return `
import os, sys, pinocchio as pin
m = pin.buildModelFromUrdf(sys.argv[1]${o.freeFlyer ? ', pin.JointModelFreeFlyer()' : ''})
lock = ${JSON.stringify(o.lock ?? [])}
if lock:
    m = pin.buildReducedModel(m, [m.getJointId(j) for j in lock], pin.neutral(m))
f = lambda x: "%.17g" % x
def se3(M):
    R, p = M.rotation, M.translation
    return ("[] { pinocchio::SE3 M; M.rotation() << " + ", ".join(f(R[i, j]) for i in range(3) for j in range(3))
            + "; M.translation() << " + ", ".join(f(x) for x in p) + "; return M; }()")
out = ["#include <pinocchio/multibody.hpp>", "inline pinocchio::Model robotModel() {", "  pinocchio::Model m;"]
for i in range(1, m.njoints):
    j = m.joints[i]
    kind = j.shortname()
    if kind == "JointModelRevoluteUnaligned":
        a = j.extract().axis
        model = "pinocchio::JointModelRevoluteUnaligned(%s, %s, %s)" % (f(a[0]), f(a[1]), f(a[2]))
    elif kind in ("JointModelFreeFlyer", "JointModelRX", "JointModelRY", "JointModelRZ", "JointModelPX", "JointModelPY", "JointModelPZ"):
        model = "pinocchio::%s()" % kind
    else:
        raise SystemExit("joint kind " + kind)
    I = m.inertias[i]
    out.append("  { auto id = m.addJoint(%d, %s, %s, \\"%s\\");" % (m.parents[i], model, se3(m.jointPlacements[i]), m.names[i]))
    out.append("    Eigen::Matrix3d I; I << %s;" % ", ".join(f(I.inertia[a, b]) for a in range(3) for b in range(3)))
    out.append("    m.appendBodyToJoint(id, pinocchio::Inertia(%s, Eigen::Vector3d(%s), I)); }" % (f(I.mass), ", ".join(f(x) for x in I.lever)))
frame = ${JSON.stringify(o.frame ?? '')}
if frame:
    fr = m.frames[m.getFrameId(frame)]
    out.append("  m.addFrame(pinocchio::Frame(\\"%s\\", %d, %s, pinocchio::OP_FRAME));" % (frame, fr.parentJoint, se3(fr.placement)))
out += ["  return m;", "}"]
print("\\n".join(out))
d = os.path.dirname(pin.__file__)
while d != "/" and not os.path.isdir(os.path.join(d, "include", "pinocchio")):
    d = os.path.dirname(d)
print("// prefix " + d)
`;
}

/**
 * C's `BEST(result, body)`: the best ns per call of `body` over 7 runs of 0.2 s, in batches of
 * `batch`, with `moving` (such as `q[0] += 1e-9`) before each call so that nothing is hoisted.
 */
export function timer(moving: string, batch: number): string {
  return `
#include <time.h>
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
#define BEST(result, body) do { result = 1e30; for (int r = 0; r < 7; r++) { long count = 0; double t0 = now(), t; \\
  do { for (int k = 0; k < ${batch}; k++) { ${moving}; body; } count += ${batch}; t = now(); } while (t - t0 < 0.2); \\
  if (1e9 * (t - t0) / count < result) result = 1e9 * (t - t0) / count; } } while (0)
`;
}

/**
 * Pinocchio's model of `urdfPath` as dir/model.hpp, `main` (C++ including "model.hpp") as
 * dir/pin.cpp compiled (at -O2, or `flags`) and run: the numbers it prints, or why there are none.
 */
export function runPinocchioCpp(
  dir: string,
  urdfPath: string,
  options: ModelOptions,
  main: string,
  flags: readonly string[] = ['-O2'],
): number[] | string {
  const python = process.env.DYNAGEN_PYTHON ?? 'python3';
  const made = spawnSync(python, ['-c', modelScript(options), urdfPath], { encoding: 'utf8' });
  if (made.status !== 0)
    return `pin is not importable, or the model has other joints (DYNAGEN_PYTHON names a python that has pin): ${made.stderr.trim().split('\n').at(-1) ?? ''}`;
  const prefix = /prefix (.*)$/m.exec(made.stdout)![1]!;
  writeFileSync(join(dir, 'model.hpp'), made.stdout);
  writeFileSync(join(dir, 'pin.cpp'), main);
  const cc = spawnSync(
    'g++',
    [
      '-std=c++17',
      ...flags,
      '-DNDEBUG',
      '-DBOOST_MPL_LIMIT_LIST_SIZE=30',
      '-DBOOST_MPL_LIMIT_VECTOR_SIZE=30',
      '-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS',
      // rnea and aba pass seven arguments through boost::fusion's invoke (default arity 6)
      '-DBOOST_FUSION_INVOKE_MAX_ARITY=12',
      `-I${join(prefix, 'include')}`,
      '-I/usr/include/eigen3',
      '-o',
      'pin',
      'pin.cpp',
      `-L${join(prefix, 'lib')}`,
      `-Wl,-rpath,${join(prefix, 'lib')}`,
      '-lpinocchio_default',
    ],
    { cwd: dir, encoding: 'utf8' },
  );
  if (cc.status !== 0)
    return `Pinocchio's C++ did not compile: ${cc.stderr.split('\n').find((l) => l.includes('error')) ?? cc.stderr.slice(0, 200)}`;
  return execFileSync(join(dir, 'pin'), { encoding: 'utf8' }).trim().split(' ').map(Number);
}
