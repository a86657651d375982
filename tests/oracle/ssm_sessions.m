## Writes the generated sessions of the SSM oracle (docs/ssm.md, "The SLICOT oracle"):
##   linear-mimo    a 4th-order linear plant, 2 inputs, 2 outputs, 1% output noise
##   duffing-mild   a two-chamber arm with a mildly stiffening spring (Duffing-type)
##   duffing-strong the same arm, strongly stiffening and with a saturating valve map
## Each has two training runs (one cut by a gap) and a test run, so N4SID stacks the data
## equations of three training parts. Any further argument is a session of a virtual rig
## (`koopman-cli simulate`, regenerate.sh makes them): it is copied as OUTDIR/<rig>, its aux
## channels dropped and a gap added in its training rows (two training parts). Numbers are
## written with 7 significant digits: the committed files are the data, whatever made them.
##
## Usage: octave --no-gui --quiet tests/oracle/ssm_sessions.m OUTDIR [RIGSESSION...]
1;

function u = excitation (K, m, ts, transition, lo, hi)
  ## METHOD.md section 9's shape: random levels, linear transitions of `transition` s,
  ## channel i shifted by (i-1)*T/3.
  t = (0:K-1)' * ts;
  u = zeros (K, m);
  for i = 1:m
    tau = t + (i - 1) * transition / 3;
    j = floor (tau / transition);
    f = tau / transition - j;
    levels = lo + (hi - lo) * rand (max (j) + 2, 1);
    u(:, i) = levels(j + 1) + f .* (levels(j + 2) - levels(j + 1));
  endfor
endfunction

function write_session (dir, name, description, ts, innames, outnames, runs)
  mkdir (dir); mkdir (fullfile (dir, "runs"));
  fid = fopen (fullfile (dir, "session.json"), "w");
  fprintf (fid, "{\n  \"format\": \"koopman-session\",\n  \"version\": 1,\n");
  fprintf (fid, "  \"name\": \"%s\",\n", name);
  fprintf (fid, "  \"rig\": { \"kind\": \"generated\", \"description\": \"%s\" },\n", description);
  fprintf (fid, "  \"sample_period\": %.17g,\n", ts);
  chan = @(names) strjoin (cellfun (@(s) sprintf ("{ \"name\": \"%s\", \"unit\": \"-\" }", s), ...
                                    names, "uniformoutput", false), ", ");
  fprintf (fid, "  \"inputs\": [ %s ],\n", chan (innames));
  fprintf (fid, "  \"outputs\": [ %s ],\n", chan (outnames));
  fprintf (fid, "  \"runs\": [\n");
  for r = 1:numel (runs)
    run = runs{r};
    fprintf (fid, "    { \"name\": \"%s\", \"file\": \"runs/%s.csv\"", run.name, run.name);
    if (isfield (run, "split"))
      fprintf (fid, ", \"split\": %d", run.split);
    else
      fprintf (fid, ", \"role\": \"%s\"", run.role);
    endif
    if (! isempty (run.gaps))
      fprintf (fid, ", \"gaps\": [%s]", strjoin (arrayfun (@num2str, run.gaps, "uniformoutput", false), ", "));
    endif
    fprintf (fid, " }%s\n", ifelse_str (r < numel (runs), ",", ""));
    data = [(0:rows (run.u)-1)' * ts, run.u, run.y];
    cf = fopen (fullfile (dir, "runs", [run.name ".csv"]), "w");
    fprintf (cf, "%s\n", strjoin ([{"t"}, innames, outnames], ","));
    fmt = [strjoin(repmat ({"%.7g"}, 1, columns (data)), ","), "\n"];
    fprintf (cf, fmt, data');
    fclose (cf);
  endfor
  fprintf (fid, "  ]\n}\n");
  fclose (fid);
endfunction

function s = ifelse_str (c, a, b)
  if (c) s = a; else s = b; endif
endfunction

function x = rk4 (f, x, u, h, substeps)
  for k = 1:substeps
    k1 = f (x, u); k2 = f (x + h/2 * k1, u); k3 = f (x + h/2 * k2, u); k4 = f (x + h * k3, u);
    x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  endfor
endfunction

function y = simulate_arm (u, ts, p)
  ## Two antagonistic chambers (first-order pressure lags behind a valve map) bend an arm
  ## against a stiffening spring: theta'' = G (p1 - p2) - k1 theta - k3 theta^3 - c theta'.
  ## Outputs: the bend angle and the tip's horizontal position sin(theta).
  valve = @(v) p.gain * (v .^ p.expo) ./ (p.sat ^ p.expo + v .^ p.expo);
  f = @(x, v) [x(2); p.G * (x(3) - x(4)) - p.k1 * x(1) - p.k3 * x(1)^3 - p.c * x(2);
               (valve (v(1)) - x(3)) / p.tau; (valve (v(2)) - x(4)) / p.tau];
  x = zeros (4, 1);
  y = zeros (rows (u), 2);
  for k = 1:rows (u)
    y(k, :) = [x(1), sin(x(1))];
    x = rk4 (f, x, u(k, :)', ts / 10, 10);
  endfor
endfunction

function y = noisy (y, level)
  y = y + level * (max (y) - min (y)) .* randn (size (y));
endfunction

args = argv ();
out = args{1};
rand ("state", 20261216); randn ("state", 1216);
ts = 0.1;

## --- linear-mimo: two damped oscillators, coupled at the outputs ---------------------------
w = [1.3, 0.55]; z = [0.25, 0.6];
Ac = [0, 1, 0, 0; -w(1)^2, -2*z(1)*w(1), 0, 0; 0, 0, 0, 1; 0, 0, -w(2)^2, -2*z(2)*w(2)];
Bc = [0, 0; 1.0, 0.4; 0, 0; -0.3, 0.5];
Cd = [1, 0, 0.5, 0; -0.3, 0, 1, 0.2];
E = expm ([Ac, Bc; zeros(2, 6)] * ts);
Ad = E(1:4, 1:4); Bd = E(1:4, 5:6);
lin = @(u) (filter_ss (Ad, Bd, Cd, u));
function y = filter_ss (A, B, C, u)
  x = zeros (rows (A), 1); y = zeros (rows (u), rows (C));
  for k = 1:rows (u)
    y(k, :) = (C * x)'; x = A * x + B * u(k, :)';
  endfor
endfunction
runs = {};
lens = [1200, 700, 700]; roles = {"train", "train", "test"}; gaps = {[499], [], []};
for r = 1:3
  u = excitation (lens(r), 2, ts, 1.5, -1, 1);
  runs{r} = struct ("name", sprintf ("run-%d", r), "role", roles{r}, "gaps", gaps{r}, ...
                    "u", u, "y", noisy (lin (u), 0.01));
endfor
write_session (fullfile (out, "linear-mimo"), "linear-mimo", ...
               "4th-order linear plant, 2 inputs, 2 outputs, 1% noise", ts, {"u1", "u2"}, {"y1", "y2"}, runs);

## --- the arm, mildly and strongly stiffening ------------------------------------------------
arms = {struct("name", "duffing-mild", "k3", 0.3, "expo", 1, "G", 2.0, ...
               "text", "two-chamber arm, mildly stiffening spring (k3 = 0.3)"), ...
        struct("name", "duffing-strong", "k3", 12, "expo", 3, "G", 6.0, ...
               "text", "two-chamber arm, strongly stiffening spring (k3 = 12), saturating valves")};
for a = 1:numel (arms)
  arm = arms{a};
  p = struct ("G", arm.G, "k1", 1.0, "k3", arm.k3, "c", 0.5, "tau", 0.4, "gain", 1.0, ...
              "sat", 0.5, "expo", arm.expo);
  runs = {};
  for r = 1:3
    u = excitation (lens(r), 2, ts, 2.0, 0, 1);
    runs{r} = struct ("name", sprintf ("run-%d", r), "role", roles{r}, "gaps", gaps{r}, ...
                      "u", u, "y", noisy (simulate_arm (u, ts, p), 0.005));
  endfor
  write_session (fullfile (out, arm.name), arm.name, arm.text, ts, {"u1", "u2"}, ...
                 {"angle", "tip_x"}, runs);
endfor

## --- the virtual rigs, compacted --------------------------------------------------------------
for a = 2:numel (args)
  rig = jsondecode (fileread (fullfile (args{a}, "session.json")));
  names = @(list) arrayfun (@(c) c.name, list, "uniformoutput", false)';
  innames = names (rig.inputs); outnames = names (rig.outputs);
  m = numel (innames); n = numel (outnames);
  run = rig.runs(1);
  data = dlmread (fullfile (args{a}, run.file), ",", 1, 0);
  kind = strrep (rig.rig.kind, "virtual-", "");
  runs = {struct("name", "run-1", "split", run.split, "gaps", [699], ...
                 "u", data(:, 2:1+m), "y", data(:, 2+m:1+m+n))};
  write_session (fullfile (out, kind), kind, ...
                 sprintf ("koopman-cli simulate %s --seed %d --samples %d --split %d, aux dropped", ...
                          kind, rig.rig.seed, rows (data), run.split), ...
                 rig.sample_period, innames, outnames, runs);
endfor
