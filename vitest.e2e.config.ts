import { defineConfig } from 'vitest/config';

/** End-to-end tests in headless Chromium against the built site (npm run test:e2e). */
export default defineConfig({
  test: {
    include: ['tests/e2e/**/*.e2e.ts'],
    fileParallelism: false,
    testTimeout: 120_000,
    hookTimeout: 60_000,
  },
});
