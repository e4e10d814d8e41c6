/**
 * Every example's LaTeX document (`dynagen derive --format latex`, the page's Download
 * .tex) compiles with pdflatex, with no line beyond the margins. pdflatex comes from
 * Debian's texlive-latex-base, which `.ci/run` installs; without it (a machine that has no
 * TeX) these tests are skipped, except in CI, where its absence is a failure.
 */
import { mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { hasPdflatex, pdflatex as compile } from '../helpers/pdflatex';
import { identificationLatex, identify } from '../../src/identification/report';
import { derive } from '../../src/dynamics/derive';
import { latexDocument, MAX_DOCUMENT_ENTRY } from '../../src/dynamics/latex-document';
import { buildReport } from '../../src/dynamics/report';
import { deriveFloating } from '../../src/dynamics/floating-derive';
import { buildFloatingReport } from '../../src/dynamics/floating-report';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { planarArm } from '../helpers/planar-arm';

const EXAMPLES = join(__dirname, '..', '..', 'examples');
const dir = mkdtempSync(join(tmpdir(), 'dynagen-tex-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));

/** An example's document: a floating one's is its closed form in blocks (floating-print.ts). */
function documentOf(file: string, options: { significance?: number } = {}): string {
  const robot = parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, file), 'utf8')));
  return latexDocument(
    robot.base === 'floating'
      ? buildFloatingReport(deriveFloating(robot), undefined, options)
      : buildReport(derive(robot), undefined, options),
  );
}

const pdflatex = (base: string, tex: string) => compile(dir, base, tex);

describe('the LaTeX document', () => {
  it('pdflatex is installed where CI runs', () => {
    if (process.env.CI)
      expect(hasPdflatex, 'pdflatex missing: apt-get install texlive-latex-base').toBe(true);
  });

  it('breaks no entry it typesets: parentheses are \\bigl/\\bigr, never \\left/\\right around sums', () => {
    const tex = documentOf('puma560.json');
    expect(tex).not.toMatch(/\\left\(\s*[^)]*[+-] /);
    expect(tex).toContain('\\bigl(');
    expect(tex).not.toContain('breqn');
  });

  it('says which entries are too long to typeset and where they are in full', () => {
    const tex = documentOf('panda7-symbolic.json');
    const notes = tex.match(/too long to typeset here/g) ?? [];
    expect(notes.length).toBeGreaterThan(0);
    expect(tex).toContain('dynagen derive --format json');
    for (const line of tex.split('\n')) expect(line.length).toBeLessThan(MAX_DOCUMENT_ENTRY + 200);
  });

  for (const file of readdirSync(EXAMPLES).filter((f) => f.endsWith('.json'))) {
    it.skipIf(!hasPdflatex)(`of ${file} compiles with pdflatex within the margins`, () => {
      const { status, log } = pdflatex(file.replace(/\.json$/, ''), documentOf(file));
      expect(status, log.slice(-2000)).toBe(0);
      expect(log).toMatch(/Output written on .*\((\d+) pages?/);
      expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    });
  }

  it.skipIf(!hasPdflatex)(
    'of a floating quadruped printed with significance compiles within the margins',
    () => {
      const tex = documentOf('solo12-floating.json', { significance: 1e-3 });
      expect(tex).toContain('Printed with significance 0.001');
      expect(tex).toContain('M_{bb}');
      const { status, log } = pdflatex('solo-significance', tex);
      expect(status, log.slice(-2000)).toBe(0);
      expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    },
  );

  it.skipIf(!hasPdflatex)(
    'printed with significance (the PUMA 560, 1e-2: tau by its entries) compiles within the margins',
    () => {
      const robot = parseRobotOrThrow(
        JSON.parse(readFileSync(join(EXAMPLES, 'puma560.json'), 'utf8')),
      );
      const tex = latexDocument(buildReport(derive(robot), undefined, { significance: 1e-2 }));
      expect(tex).toContain('Printed with significance 0.01');
      const { status, log } = pdflatex('puma-significance', tex);
      expect(status, log.slice(-2000)).toBe(0);
      expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    },
  );

  it.skipIf(!hasPdflatex)(
    'of a planar 12R arm in its absolute angles compiles with pdflatex within the margins',
    () => {
      const r = buildReport(derive(parseRobotOrThrow(planarArm(12))));
      expect(r.coordinates).toBeDefined();
      const { status, log } = pdflatex('planar12', latexDocument(r));
      expect(status, log.slice(-2000)).toBe(0);
      expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
    },
  );

  for (const file of ['puma560-symbolic.json', 'panda7-symbolic.json', 'scara.json'])
    it.skipIf(!hasPdflatex)(
      `dynagen identify --format latex of ${file} compiles within the margins`,
      () => {
        const robot = parseRobotOrThrow(JSON.parse(readFileSync(join(EXAMPLES, file), 'utf8')));
        const tex = identificationLatex(identify(robot).report);
        const { status, log } = pdflatex(`identify-${file.replace(/\.json$/, '')}`, tex);
        expect(status, log.slice(-2000)).toBe(0);
        expect(log.match(/Overfull \\hbox.*/g) ?? []).toEqual([]);
      },
    );
});
