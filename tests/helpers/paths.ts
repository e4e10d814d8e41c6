import { join } from 'node:path';

/** The project's own copy of the reference vectors (tests read nothing outside the repository). */
export const VECTORS_DIR = join(__dirname, '..', 'fixtures', 'vectors');

/** The project's copy of the URDF reference robots (UR5, Panda) with their licenses. */
export const URDF_DIR = join(__dirname, '..', 'fixtures', 'urdf');

/** The example robots of the page's menu. */
export const EXAMPLES_DIR = join(__dirname, '..', '..', 'examples');
