#!/usr/bin/env node
// The package's command: runs the TypeScript entry point through tsx.
import { register } from 'tsx/esm/api';

register();
await import('../src/cli/entry.ts');
