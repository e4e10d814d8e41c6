/**
 * Code over the base parameters (`codegen --params base`): the code generator takes them
 * as data (codegen/functions.ts's BaseParameterSet), identification finds them. This is
 * where the two meet, for the command line, the worker and the library.
 */
import type { CodegenOptions } from '../codegen/generate';
import type { RobotModel } from '../robot/types';
import { baseParameters } from './base-params';
import { identificationModel } from './standard-params';

/** `options` with the robot's base parameters when they ask for code over them. */
export function withBaseParameters(model: RobotModel, options: CodegenOptions): CodegenOptions {
  if (options.params !== 'base' || options.base) return options;
  return { ...options, base: baseParameters(identificationModel(model)) };
}
