/**
 * `dynagen derive --format steps|steps-latex|steps-json [--link N]` and `dynagen check`
 * (issue 24): the JSON's schema (docs/steps-json.md), the exit statuses of check (0 equal,
 * 1 not, with the difference on standard output, 2 bad input), and the worked solution of
 * every example compiling with pdflatex within its margins (skipped without TeX, except in
 * CI).
 */
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { hasPdflatex, pdflatex as compile } from '../helpers/pdflatex';
import { cli } from '../helpers/cli';
import { EXAMPLES_DIR, fixedBaseExamples } from '../helpers/paths';

const ex = (f: string) => join(EXAMPLES_DIR, f);
const dir = mkdtempSync(join(tmpdir(), 'dynagen-steps-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

describe('derive --format steps-json', () => {
  it('is one object: A, T, J, U (null for j > i), U2, D, H, G with terms per link p, F', () => {
    const r = cli('derive', ex('planar-2r.json'), '--format', 'steps-json');
    expect(r.status).toBe(0);
    const s = JSON.parse(r.out);
    expect(s.n).toBe(2);
    expect(s.A).toHaveLength(2);
    expect(s.T[1]).toHaveLength(4);
    expect(s.T[1][0][3]).toEqual({
      text: 'l1*C1 + l2*C12',
      latex: expect.stringContaining('C_{12}'),
    });
    expect(s.J[0][3][3].text).toBe('m1');
    expect(s.U[0][1]).toBeNull();
    expect(s.U[1][0][0][3].text).toBe('-(l1*S1 + l2*S12)');
    expect(s.U2[1][0][1]).not.toBeNull();
    expect(s.U2[1][1][0]).toBeNull();
    // D11 = Tr(U11 J1 U11ᵀ) + Tr(U21 J2 U21ᵀ)
    expect(s.D[0][0].terms.map((t: { p: number }) => t.p)).toEqual([0, 1]);
    expect(s.D[0][0].terms[0].entry.text).toBe('l1^2*m1');
    expect(s.D[0][0].total.text).toBe('2*l1*l2*m2*C2 + l1^2*m1 + l1^2*m2 + l2^2*m2');
    expect(s.H[0][0][1].total.text).toBe('-l1*l2*m2*S2');
    expect(s.G[1].terms).toEqual([
      { p: 1, entry: expect.objectContaining({ text: 'g*l2*m2*C12' }) },
    ]);
    expect(s.F[1].text).toContain('qdd2');
    expect(s.inputs.columns).toEqual(['theta', 'd', 'a', 'alpha']);
  });

  it('--link N gives that link’s rows only', () => {
    const r = cli('derive', ex('puma560.json'), '--format', 'steps-json', '--link', '6');
    expect(r.status).toBe(0);
    const s = JSON.parse(r.out);
    expect(s.links).toEqual([5]);
    expect(s.D[0]).toBeNull();
    expect(s.D[5]).toHaveLength(6);
    expect(s.T).toHaveLength(6);
    expect(cli('derive', ex('puma560.json'), '--format', 'steps', '--link', '7').err).toMatch(
      /--link must be a link of the robot, 1 to 6/,
    );
    expect(cli('derive', ex('puma560.json'), '--link', '2').err).toMatch(/--link N goes with/);
  });

  it('the text names every step in the paper’s order', () => {
    const r = cli('derive', ex('stanford-1988.json'), '--format', 'steps');
    expect(r.status).toBe(0);
    const order = [
      '## 1. The inputs',
      'J1 = ',
      'A1 = ',
      'T03 = ',
      'U32 = ',
      'D11 = Tr(',
      'H123',
      'G2 = ',
      'F3 = ',
    ];
    const at = order.map((s) => r.out.indexOf(s));
    expect(at.every((x) => x >= 0)).toBe(true);
    expect([...at].sort((a, b) => a - b)).toEqual(at);
  });
});

describe('dynagen check', () => {
  it('exits 0 when equal, in any written form', () => {
    const r = cli('check', ex('planar-2r.json'), 'D12', 'm2*l2*(l2 + l1*cos(q2))');
    expect(r).toEqual({ status: 0, out: "equal: your D12 is dynagen's\n", err: '' });
  });

  it('exits 1 with the difference and what is missing on standard output', () => {
    const r = cli('check', ex('planar-2r.json'), 'D11', 'm1*l1^2 + m2*(l1^2 + l2^2)');
    expect(r.status).toBe(1);
    expect(r.out).toContain('your D11 misses in the terms: 2*l1*l2*m2*C2');
    expect(r.out).toContain("difference (yours - dynagen's): -2*l1*l2*m2*C2");
    const j = JSON.parse(
      cli('check', ex('planar-2r.json'), 'D11', 'm1*l1^2', '--format', 'json').out,
    );
    expect(j.equal).toBe(false);
    expect(j.findings[0]).toMatch(/misses/);
  });

  it('exits 2 on bad input, with a message', () => {
    const r = cli('check', ex('planar-2r.json'), 'D11', 'tan(q1)');
    expect(r.status).toBe(2);
    expect(r.err).toMatch(/unknown function "tan"/);
    expect(cli('check', ex('planar-2r.json'), 'Q11', '1').status).toBe(2);
    expect(cli('check', ex('planar-2r.json'), 'D11').status).toBe(2);
  });
});

const pdflatex = (base: string, tex: string) => compile(dir, base, tex);

describe('the worked solution (--format steps-latex)', () => {
  it('pdflatex is installed where CI runs', () => {
    if (process.env.CI) expect(hasPdflatex, 'apt-get install texlive-latex-base').toBe(true);
  });

  // the 7-joint Panda's steps run to hundreds of pages; every other example
  const files = fixedBaseExamples().filter((f) => f.endsWith('.json') && !f.startsWith('panda'));
  for (const file of files) {
    it.skipIf(!hasPdflatex)(`of ${file} compiles with pdflatex within the margins`, () => {
      const r = cli('derive', ex(file), '--format', 'steps-latex');
      expect(r.status).toBe(0);
      expect(r.out).toContain('\\tag{2.6}');
      const { status, log } = pdflatex(`steps-${file.replace(/\.json$/, '')}`, r.out);
      expect(status, log.slice(-2000)).toBe(0);
      expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    });
  }
  it.skipIf(!hasPdflatex)('of one link of the Panda compiles within the margins', () => {
    const r = cli('derive', ex('panda.json'), '--format', 'steps-latex', '--link', '7');
    const { status, log } = pdflatex('steps-panda-7', r.out);
    expect(status, log.slice(-2000)).toBe(0);
    expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    expect(readFileSync(join(dir, 'steps-panda-7.tex'), 'utf8')).toContain("Link 7's rows only");
  });
});
