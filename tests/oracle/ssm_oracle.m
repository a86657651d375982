## The SLICOT oracle of the SSM (docs/ssm.md): identifies the training parts written by
## ssm_oracle_data with Octave's control package (SLICOT IB01AD/IB01BD, METH = 'N'),
##   n4sid (iddata (y, u, 1), 's', 10, 'n', nx)      (one experiment per training part)
## for every requested order, scores SLICOT's model's free run as METHOD.md section 7 does for
## ours (initial state: least squares over the first L = min(K, max(50, 10 nx)) samples of
## each part, truncated at 1e-10; scored rows d+1 ... K-1, d = 1; pooled NRMSE per output,
## combined sqrt(sum NRMSE_j^2)) and writes the reference numbers as JSON.
##
## Usage: octave --no-gui --quiet ssm_oracle.m PARTSDIR "ORDERS" OUT.json SESSION
## (SESSION: the session folder relative to tests/data, recorded for the test.)
1;
pkg load control

function x0 = initial_state (A, B, C, D, u, y, len)
  nx = rows (A); n = rows (C);
  O = zeros (len * n, nx); r = zeros (len * n, 1);
  x = zeros (nx, 1); P = C;
  for k = 1:len
    O((k-1)*n+1:k*n, :) = P; P = P * A;
    r((k-1)*n+1:k*n) = y(k, :)' - (C * x + D * u(k, :)');
    x = A * x + B * u(k, :)';
  endfor
  [U, S, V] = svd (O, "econ"); s = diag (S);
  keep = s > 1e-10 * s(1);
  x0 = V(:, keep) * ((U(:, keep)' * r) ./ s(keep));
endfunction

function [yhat, diverged] = free_run (A, B, C, D, u, x0, ymean)
  x = x0; yhat = zeros (rows (u), rows (C)); diverged = false;
  for k = 1:rows (u)
    yk = C * x + D * u(k, :)';
    if (any (! isfinite (yk)) || max (abs (yk + ymean(:))) > 1e6)
      diverged = true; return;
    endif
    yhat(k, :) = yk'; x = A * x + B * u(k, :)';
  endfor
endfunction

function s = score (A, B, C, D, parts, role, ymean, d)
  err = []; meas = []; status = "ok";
  for p = 1:numel (parts)
    if (! strcmp (parts{p}.role, role)) continue; endif
    u = parts{p}.u; y = parts{p}.y; K = rows (u);
    len = min (K, max (50, 10 * rows (A)));
    [yhat, diverged] = free_run (A, B, C, D, u, initial_state (A, B, C, D, u, y, len), ymean);
    if (diverged) status = "diverged"; continue; endif
    rows_ = (d + 2):K;                         # 0-based rows d+1 ... K-1
    err = [err; yhat(rows_, :) - y(rows_, :)]; meas = [meas; y(rows_, :)];
  endfor
  s = struct ("status", status, "samples", rows (meas));
  if (strcmp (status, "ok"))
    per = sqrt (mean (err .^ 2, 1)) ./ (max (meas, [], 1) - min (meas, [], 1));
    s.nrmse = sqrt (sum (per .^ 2)); s.nrmse_per_output = {num2cell(per)};
  else
    s.nrmse = []; s.nrmse_per_output = [];
  endif
endfunction

function j = matrix_json (M)
  j = struct ("rows", rows (M), "cols", columns (M), "data", {num2cell(reshape (M', 1, []))});
endfunction

args = argv ();
dir = args{1}; orders = str2num (args{2}); out = args{3}; session = args{4};
manifest = jsondecode (fileread (fullfile (dir, "parts.json")));
m = manifest.inputs; n = manifest.outputs; d = 1; s = 10;
parts = {}; ytrain = {}; utrain = {};
for p = 1:numel (manifest.parts)
  entry = manifest.parts(p);
  data = dlmread (fullfile (dir, entry.file), ",");
  parts{end+1} = struct ("role", entry.role, "u", data(:, 1:m), "y", data(:, m+1:m+n));
  if (strcmp (entry.role, "train"))
    ytrain{end+1} = parts{end}.y; utrain{end+1} = parts{end}.u;
  endif
endfor
dat = iddata (ytrain, utrain, 1);
## The singular values IB01AD reports (METH = 'N', ALG = 'C', the defaults of n4sid).
sv = __sl_ib01ad__ (dat.y, dat.u, s, 0, 1, 0, 1, 1, 0.0, 0.0);
fits = {};
for nx = orders
  sys = n4sid (dat, "s", s, "n", nx);
  [A, B, C, D] = ssdata (sys);
  fits{end+1} = struct ("order", nx, "A", matrix_json (A), "B", matrix_json (B), ...
                        "C", matrix_json (C), "D", matrix_json (D), ...
                        "spectral_radius", max (abs (eig (A))), ...
                        "train", score (A, B, C, D, parts, "train", manifest.output_mean, d), ...
                        "test", score (A, B, C, D, parts, "test", manifest.output_mean, d));
  printf ("%s nx=%d: SLICOT train %.6g test %.6g\n", manifest.session, nx, ...
          fits{end}.train.nrmse, fits{end}.test.nrmse);
endfor
result = struct ("session", session, "generated_by", ...
                 sprintf ("Octave %s, control %s: n4sid (iddata (y, u, 1), 's', 10, 'n', nx)", ...
                          OCTAVE_VERSION, pkg ("describe", "control"){1}.version), ...
                 "block_rows", s, "delays", d, "training_parts", numel (ytrain), ...
                 "singular_values", sv', "fits", {fits});
fid = fopen (out, "w"); fputs (fid, jsonencode (result)); fputs (fid, "\n"); fclose (fid);
