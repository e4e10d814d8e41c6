/** pdflatex for the tests of LaTeX documents (Debian's texlive-latex-base, installed by CI). */
import { spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

export const hasPdflatex = spawnSync('pdflatex', ['--version'], { encoding: 'utf8' }).status === 0;

/** `tex` written as `base`.tex in `dir` and compiled: status and log. */
export function pdflatex(
  dir: string,
  base: string,
  tex: string,
): { status: number | null; log: string } {
  writeFileSync(join(dir, `${base}.tex`), tex);
  const r = spawnSync(
    'pdflatex',
    ['-interaction=nonstopmode', '-halt-on-error', '-no-shell-escape', `${base}.tex`],
    { cwd: dir, encoding: 'utf8', timeout: 300_000 },
  );
  return { status: r.status, log: readFileSync(join(dir, `${base}.log`), 'utf8') };
}
