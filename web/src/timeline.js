// Playback clock over a run's time axis: play, pause, scrub, speed, loop, and
// which events were crossed by a step. Pure: the DOM controls live in
// timeline_ui.js and drive this object.

export const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 5, 10];
export const MIN_SPEED = SPEEDS[0];
export const MAX_SPEED = SPEEDS[SPEEDS.length - 1];

export class Timeline {
  constructor(t0, t1, events = []) {
    if (!(t1 >= t0)) throw new Error(`timeline: end ${t1} before start ${t0}`);
    this.t0 = t0;
    this.t1 = t1;
    this.events = events;
    this.time = t0;
    this.playing = false;
    this.speed = 1;
    this.loop = false;
    this.listeners = new Set();
  }

  onChange(fn) { this.listeners.add(fn); return () => this.listeners.delete(fn); }

  // `crossed`: events with previous < e.t <= time while moving forward
  // (the flashes of this step); empty on a backward jump.
  emit(previous, crossed = []) {
    for (const fn of this.listeners) fn(this.time, previous, crossed);
  }

  setSpeed(s) {
    if (!(s >= MIN_SPEED && s <= MAX_SPEED)) throw new Error(`timeline: speed ${s} outside [${MIN_SPEED}, ${MAX_SPEED}]`);
    this.speed = s;
  }

  seek(t) {
    const previous = this.time;
    this.time = Math.min(this.t1, Math.max(this.t0, t));
    this.emit(previous);
  }

  play() {
    if (this.time >= this.t1 && !this.loop) this.seek(this.t0);
    this.playing = true;
  }

  pause() { this.playing = false; }

  // Advance by `wallSeconds` of real time at the current speed.
  tick(wallSeconds) {
    if (!this.playing || !(wallSeconds > 0)) return;
    const previous = this.time;
    const span = this.t1 - this.t0;
    let t = this.time + wallSeconds * this.speed;
    let crossed;
    if (t > this.t1) {
      if (this.loop && span > 0) {
        crossed = this.eventsIn(previous, this.t1).concat(this.eventsIn(-Infinity, this.t0 + ((t - this.t0) % span)));
        t = this.t0 + ((t - this.t0) % span);
      } else {
        crossed = this.eventsIn(previous, this.t1);
        t = this.t1;
        this.playing = false;
      }
    } else {
      crossed = this.eventsIn(previous, t);
    }
    this.time = t;
    this.emit(previous, crossed);
  }

  // Events with a < e.t <= b (an event exactly at t0 is crossed from -Infinity).
  eventsIn(a, b) {
    return this.events.filter((e) => e.t > a && e.t <= b);
  }
}
