import { join } from 'node:path';

/** ../shared/vectors beside the project (also where CI lays shared/). */
export const VECTORS_DIR = join(__dirname, '..', '..', '..', 'shared', 'vectors');
