// Where to click on a generated pipe (core/synth's ground truth): points on
// its surface facing the nearest scanner station, and a camera on the line
// from that point to the station (what the scanner saw from there, nearer).
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const norm = (a) => Math.sqrt(dot(a, a));
const unit = (a) => mul(a, 1 / norm(a));

export function clickTargets(pipe, stations, fractions, cameraDistance = 1.6) {
  const { axis_point: p0, direction, radius, length } = pipe.cylinder;
  const d = unit(direction);
  return fractions.map((f) => {
    const onAxis = add(p0, mul(d, f * length));
    const station = stations.reduce((best, s) => (norm(sub(s, onAxis)) < norm(sub(best, onAxis)) ? s : best));
    const toStation = sub(station, onAxis);
    const across = unit(sub(toStation, mul(d, dot(toStation, d))));
    const surface = add(onAxis, mul(across, radius));
    const camera = add(surface, mul(unit(sub(station, surface)), cameraDistance));
    return { surface, camera };
  });
}

export function pickDistanceToAxis(pipe, point) {
  const d = unit(pipe.cylinder.direction);
  const v = sub(point, pipe.cylinder.axis_point);
  return norm(sub(v, mul(d, dot(v, d))));
}
