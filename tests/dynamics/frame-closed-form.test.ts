/**
 * A frame's pose and Jacobian in closed form (issue 31 part 4): the symbolic planar 2R's
 * position Jacobian is the textbook's exactly (the checker's canonical polynomials) and reads
 * as textbooks print it; on random robots (both DH conventions, urdf joints, trees, prismatic
 * joints, symbolic parameters, a tool with a symbolic offset) ⁰T_F and J_F evaluated at states
 * agree with the numeric frames to 1e-9, and the Steps' column-by-column J (from z and p) is
 * the same polynomial matrix; `derive --frames` prints them in text, LaTeX (pdflatex compiles
 * it) and JSON; `check` takes J11, J[2,3], J and T0F, with --frame.
 */
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { checkAnswer } from '../../src/dynamics/check-answer';
import { derive } from '../../src/dynamics/derive';
import { frameClosedForm, jacobianColumnSteps } from '../../src/dynamics/frame-polys';
import { buildReport } from '../../src/dynamics/report';
import { latexDocument } from '../../src/dynamics/latex-document';
import { buildStepsReport } from '../../src/dynamics/steps-report';
import { framesAtState } from '../../src/numeric/frames';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { stateValues } from '../../src/numeric/state-values';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { cli } from '../helpers/cli';
import { EXAMPLES_DIR as EXAMPLES } from '../helpers/paths';
import { relativeError } from '../helpers/compare';
import { hasPdflatex, pdflatex } from '../helpers/pdflatex';
import { rng } from '../helpers/random';
import { randomRobot, randomState } from '../helpers/random-robot';

const dir = mkdtempSync(join(tmpdir(), 'dynagen-frame-closed-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

const planar2r = {
  name: 'planar 2R',
  convention: 'standard',
  gravity: ['0', '-g', '0'],
  links: [
    { type: 'R', a: 'l1', mass: 'm1', com: ['-l1/2', '0', '0'] },
    { type: 'R', a: 'l2', mass: 'm2', com: ['-l2/2', '0', '0'] },
  ],
};

describe('frames in closed form', () => {
  it('the symbolic planar 2R: the textbook position Jacobian, exactly, printed as textbooks do', () => {
    const d = derive(parseRobotOrThrow(planar2r), { exact: true });
    const textbook =
      '[[-l1*sin(q1) - l2*sin(q1 + q2), -l2*sin(q1 + q2)], [l1*cos(q1) + l2*cos(q1 + q2), l2*cos(q1 + q2)], [0, 0]]';
    expect(checkAnswer(d, 'J', textbook).equal).toBe(true);
    expect(checkAnswer(d, 'J11', '-l1*sin(q1) - l2*sin(q1+q2)').equal).toBe(true);
    expect(checkAnswer(d, 'J[2,2]', 'l2*cos(q1+q2)').equal).toBe(true);
    expect(checkAnswer(d, 'J[6,1]', '1').equal).toBe(true);
    const wrong = checkAnswer(d, 'J12', '-l1*sin(q1) - l2*sin(q1+q2)');
    expect(wrong.equal).toBe(false);
    expect(checkAnswer(d, 'T0F[1,4]', 'l1*C1 + l2*C12').equal).toBe(true);
    const r = buildReport(d, undefined, { frames: ['link2'] });
    const J = r.frames![0]!.J.map((row) => row.map((x) => x.text));
    expect(J.slice(0, 2)).toEqual([
      ['-l1*S1 - l2*S12', '-l2*S12'],
      ['l1*C1 + l2*C12', 'l2*C12'],
    ]);
    expect(J.slice(2)).toEqual([
      ['0', '0'],
      ['0', '0'],
      ['0', '0'],
      ['1', '1'],
    ]);
    expect(r.frames![0]!.J[0]![0]!.latex).toBe('-l_{1} S_{1} - l_{2} S_{12}');
  });

  it.each([
    ['standard', 4, false],
    ['modified', 5, false],
    ['urdf', 4, true],
    ['standard', 5, true],
  ] as const)(
    'random %s-convention robots (%s joints, tree %s): T0F and J agree with the numeric frames; the steps’ columns are J',
    (convention, n, tree) => {
      for (let seed = 0; seed < 2; seed++) {
        const doc = randomRobot(rng(800 + 13 * seed + n), { n, convention, tree, symbolic: 0.3 });
        const model = parseRobotOrThrow({
          ...doc,
          values: { ...(doc.values as object), Lt: 0.15 },
          frames: [
            { name: 'tool', link: n, xyz: [0.1, 'Lt', -0.05], rpy: [0.3, -0.2, 1.1] },
            { name: 'mid', link: 2, xyz: [0, 0, 0.2], rpy: [Math.PI / 2, 0, 0] },
          ],
        });
        const d = derive(model);
        const nr = numericRobot(model);
        for (const name of ['tool', 'mid', 'link1']) {
          const f = frameClosedForm(d, name);
          // the column-by-column construction is the same polynomial matrix
          const steps = jacobianColumnSteps(d, f);
          for (const c of steps.columns)
            c.column.forEach((x, r) =>
              expect(
                relativeError(
                  [x.evaluate(stateValues(d, randomState(rng(c.joint), n)))],
                  [f.J[r]![c.joint]!.evaluate(stateValues(d, randomState(rng(c.joint), n)))],
                ),
              ).toBeLessThan(1e-12),
            );
          for (let k = 0; k < 3; k++) {
            const s = randomState(rng(k + 40 * seed), n);
            const values = stateValues(d, s);
            const numeric = framesAtState(model, nr, [name], s.q, s.qd).frames[name]!;
            const pose = [
              [...f.T.R[0], f.T.p[0]],
              [...f.T.R[1], f.T.p[1]],
              [...f.T.R[2], f.T.p[2]],
            ].map((row) => row.map((p) => p.evaluate(values)));
            expect(relativeError(pose, numeric.pose.slice(0, 3)), `${name} pose`).toBeLessThan(
              1e-9,
            );
            const J = f.J.map((row) => row.map((p) => p.evaluate(values)));
            expect(relativeError(J, numeric.J.local_world_aligned), `${name} J`).toBeLessThan(1e-9);
          }
        }
      }
    },
  );

  it('derive --frames prints T0F and J in text, LaTeX and JSON; names a frame that is not there', () => {
    const robot = join(dir, 'planar.json');
    writeFileSync(
      robot,
      JSON.stringify({ ...planar2r, frames: [{ name: 'tool', link: 2, xyz: ['lt', 0, 0] }] }),
    );
    const text = cli('derive', robot, '--frames', 'tool,link1');
    expect(text.status, text.err).toBe(0);
    expect(text.out).toContain('## Frame tool (on link 2): pose T0F (rows)');
    expect(text.out).toContain('[ -l1*S1 - l2*S12 - lt*S12, -S12*(l2 + lt) ]');
    expect(text.out).toContain('## Frame link1: Jacobian J');
    const json = JSON.parse(cli('derive', robot, '--frames', 'tool', '--format', 'json').out);
    expect(json.frames[0].name).toBe('tool');
    expect(json.frames[0].link).toBe(2);
    expect(json.frames[0].J).toHaveLength(6);
    expect(json.frames[0].J[0][1].text).toBe('-S12*(l2 + lt)');
    expect(json.frames[0].T[0][3].text).toBe('l1*C1 + l2*C12 + lt*C12');
    const latex = cli('derive', robot, '--frames', 'tool', '--format', 'latex').out;
    expect(latex).toContain('\\subsection*{Frame tool (on link 2)}');
    expect(latex).toContain('J_{1,1} = -l_{1} S_{1} - l_{2} S_{12} - l_{t} S_{12}');
    const bad = cli('derive', robot, '--frames', 'gripper');
    expect(bad.status).toBe(2);
    expect(bad.err).toMatch(/frames: there is no frame "gripper"/);
    // check: J11 of the tool (the default frame), or of another with --frame
    expect(cli('check', robot, 'J11', '-l1*sin(q1) - (l2 + lt)*sin(q1 + q2)').status).toBe(0);
    expect(cli('check', robot, 'J11', '-l1*sin(q1)', '--frame', 'link1').status).toBe(0);
    expect(cli('check', robot, 'J11', '-l1*sin(q1)').status).toBe(1);
    const range = cli('check', robot, 'J[7,1]', '0');
    expect(range.status).toBe(2);
    expect(range.err).toMatch(/rows 1 to 6 .* columns 1 to 2/);
    expect(cli('check', robot, 'T0F', '[[1]]').err).toMatch(/T0F is a 4×4 matrix/);
    expect(cli('check', robot, 'J1[1,1]', 'm1*l1^2/4').status).toBe(0); // J1 is still the pseudo-inertia
  });

  it.skipIf(!hasPdflatex)(
    'the LaTeX with a symbolic PUMA’s tool frame compiles within the margins',
    () => {
      const puma = parseRobotOrThrow({
        ...JSON.parse(readFileSync(join(EXAMPLES, 'puma560-symbolic.json'), 'utf8')),
        frames: [{ name: 'tool', link: 6, xyz: [0, 0, 'dt'] }],
      });
      const tex = latexDocument(buildReport(derive(puma), undefined, { frames: ['tool'] }));
      const { status, log } = pdflatex(dir, 'puma-tool', tex);
      expect(status, log.slice(-2000)).toBe(0);
      expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    },
  );

  it('the steps build the tool’s Jacobian column by column from z and p', () => {
    const model = parseRobotOrThrow({
      ...planar2r,
      frames: [{ name: 'tool', link: 2, xyz: ['lt', 0, 0] }],
    });
    const r = buildStepsReport(derive(model, { exact: true, coordinates: 'joint' }), {
      maxTerms: 1e6,
    });
    expect(r.frame.name).toBe('tool');
    expect(r.frame.columns.map((c) => [c.frame, c.z.map((x) => x.text)])).toEqual([
      [0, ['0', '0', '1']],
      [1, ['0', '0', '1']],
    ]);
    expect(r.frame.columns[1]!.p.map((x) => x.text)).toEqual(['l1*C1', 'l1*S1', '0']);
    expect(r.frame.columns[1]!.column[0]!.text).toBe('-S12*(l2 + lt)');
    const robot = join(dir, 'planar-tool.json');
    writeFileSync(
      robot,
      JSON.stringify({ ...planar2r, frames: [{ name: 'tool', link: 2, xyz: ['lt', 0, 0] }] }),
    );
    const text = cli('derive', robot, '--format', 'steps').out;
    expect(text).toContain('## The Jacobian of frame tool (on link 2)');
    expect(text).toContain('joint 2 (R): z1 = [0, 0, 1], p1 = [l1*C1, l1*S1, 0]');
    // without a tool, the last link's frame
    const plain = join(dir, 'planar-plain.json');
    writeFileSync(plain, JSON.stringify(planar2r));
    expect(cli('derive', plain, '--format', 'steps').out).toContain(
      '## The Jacobian of frame link2',
    );
  });
});
