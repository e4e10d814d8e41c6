/**
 * dynagen's joint names, in its order, for each fixture case of
 * scripts/pinocchio-derivatives-reference.py (the import the tests make):
 *   npx tsx scripts/fixture-joint-names.ts > /tmp/names.json
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { importUrdf } from '../src/urdf/urdf-import';

const dir = join(import.meta.dirname, '..', 'tests', 'fixtures', 'urdf');
const names = (file: string, options = {}) =>
  (importUrdf(readFileSync(join(dir, file), 'utf8'), options).doc.links as { name: string }[]).map(
    (l) => l.name,
  );
process.stdout.write(
  JSON.stringify({
    ur5: names('ur5_robot.urdf'),
    panda: names('panda.urdf', { tip: 'panda_hand' }),
    'panda-tree': names('panda.urdf'),
    'dual-panda-tree': names('dual-panda.urdf'),
  }) + '\n',
);
