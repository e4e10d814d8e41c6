import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';

/** The project's own copy of the reference vectors (tests read nothing outside the repository). */
export const VECTORS_DIR = join(__dirname, '..', 'fixtures', 'vectors');

/** The project's copy of the URDF reference robots (UR5, Panda) with their licenses. */
export const URDF_DIR = join(__dirname, '..', 'fixtures', 'urdf');

/** The example robots of the page's menu. */
export const EXAMPLES_DIR = join(__dirname, '..', '..', 'examples');

/**
 * The examples' file names whose base is fixed: those the closed form, identification, URDF
 * export and the derivatives are written for (a floating example has tests of its own:
 * tests/model/floating-base.test.ts, tests/codegen/floating-code.test.ts).
 */
export function fixedBaseExamples(): string[] {
  return readdirSync(EXAMPLES_DIR).filter(
    (f) =>
      f.endsWith('.json') &&
      (JSON.parse(readFileSync(join(EXAMPLES_DIR, f), 'utf8')) as { base?: string }).base !==
        'floating',
  );
}
