import { readFileSync } from 'node:fs';
import { generatedFunctions } from './src/codegen/functions';
import { countOps } from './src/codegen/dag';
import { parseRobotOrThrow } from './src/robot/parse';
import { importUrdf } from './src/urdf/urdf-import';
const model = parseRobotOrThrow(importUrdf(readFileSync(process.argv[2]!, 'utf8'), { floating: true }).doc);
const f = generatedFunctions(model, ['tau', 'M', 'fd', 'dtau', 'dfd']);
for (const k of ['tau', 'M', 'fd', 'dtau', 'dfd'] as const) { const c = countOps(f.outputs[k]); console.log(k, c.mul + c.add); }
