import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Timeline, SPEEDS } from '../../src/timeline.js';

const events = [{ t: 1, name: 'a', kind: 'impact' }, { t: 2, name: 'b', kind: 'latch' }];

test('playing advances by wall time times speed and reports crossed events', () => {
  const tl = new Timeline(0, 4, events);
  const seen = [];
  tl.onChange((t, prev, crossed) => seen.push({ t, prev, crossed: crossed.map((e) => e.name) }));
  tl.tick(1); // paused: nothing
  assert.equal(seen.length, 0);
  tl.play();
  tl.setSpeed(2);
  tl.tick(0.75);
  assert.deepEqual(seen.at(-1), { t: 1.5, prev: 0, crossed: ['a'] });
  tl.setSpeed(0.1);
  tl.tick(5);
  assert.deepEqual(seen.at(-1), { t: 2, prev: 1.5, crossed: ['b'] });
});

test('without loop playback stops at the end; with loop it wraps and crosses events again', () => {
  const tl = new Timeline(0, 4, events);
  tl.play();
  tl.tick(10);
  assert.equal(tl.time, 4);
  assert.equal(tl.playing, false);
  tl.play(); // from the end without loop: restart
  assert.equal(tl.time, 0);
  tl.loop = true;
  tl.seek(3.5);
  let crossed = null;
  tl.onChange((_t, _p, c) => { crossed = c.map((e) => e.name); });
  tl.tick(2); // 3.5 -> 5.5 wraps to 1.5
  assert.equal(tl.time, 1.5);
  assert.equal(tl.playing, true);
  assert.deepEqual(crossed, ['a']);
});

test('seek clamps, crosses no events (no flash when scrubbing), speeds span x0.1..x10', () => {
  const tl = new Timeline(0, 4, events);
  let crossed = null;
  tl.onChange((_t, _p, c) => { crossed = c; });
  tl.seek(3);
  assert.deepEqual(crossed, []);
  tl.seek(-2);
  assert.equal(tl.time, 0);
  tl.seek(99);
  assert.equal(tl.time, 4);
  assert.equal(SPEEDS[0], 0.1);
  assert.equal(SPEEDS.at(-1), 10);
  assert.throws(() => tl.setSpeed(20));
  assert.throws(() => tl.setSpeed(0.01));
  assert.throws(() => new Timeline(1, 0));
});
