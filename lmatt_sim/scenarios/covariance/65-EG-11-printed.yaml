format: lmatt-65-EG-11-printed/1
source: >-
  MSC Internal Note 65-EG-11 (A. M. Mills, R. H. Kidd III, T. M. Carney, J. H. Suddath and
  others, 12 March 1965), Tables II
  and III, typed from the OCR scan in shared/seeds/65-EG-11.txt.
# Transcription rules (see docs/covariance-study.md, 'The printed values'):
#  - a value the scan lost or garbled beyond doubt is null;
#  - digits the scan ran together, e.g. '26696', are split into the two columns (266., .96)
#    only where the row and column are unambiguous;
#  - IIIb-2 AGS A.B.H. dispersion '1403.' is read as 403. (the '1' is a rule line);
#  - IIId-1 totals for PGNCS D.A. and AGS A.B.H. are the same runs as the 2-minute rows of
#    IIIe; the single printed total 44.06 is the PGNCS A.B.H. row;
#  - IIIe: only the uncertainty column and the AGS A.B.H. 1-minute dispersions are
#    legible in place; the PGNCS 1-minute dispersion 405./.99 is as printed in that row.
criteria:
  - {table: IIa, case: pgncs_da, ratio: 0.1, deadband_fps: 3.0, corrections: 1, dv_mid_fps: 20.27, dv_total_fps: 40.36}
  - {table: IIa, case: pgncs_da, ratio: 0.2, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 21.8, dv_total_fps: 30.19}
  - {table: IIa, case: pgncs_da, ratio: 0.3, deadband_fps: 3.0, corrections: 3, dv_mid_fps: 23.71, dv_total_fps: 28.51}
  - {table: IIa, case: pgncs_da, ratio: 0.4, deadband_fps: 3.0, corrections: 4, dv_mid_fps: 24.93, dv_total_fps: 29.14}
  - {table: IIa, case: mit_da, ratio: 0.1, deadband_fps: 3.0, corrections: 1, dv_mid_fps: 23.51, dv_total_fps: 54.86}
  - {table: IIa, case: mit_da, ratio: 0.2, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 25.85, dv_total_fps: 37.6}
  - {table: IIa, case: mit_da, ratio: 0.3, deadband_fps: 3.0, corrections: 3, dv_mid_fps: 28.16, dv_total_fps: 34.33}
  - {table: IIa, case: mit_da, ratio: 0.4, deadband_fps: 3.0, corrections: null, dv_mid_fps: 28.48, dv_total_fps: 33.55}   # count illegible
  - {table: IIb, case: pgncs_da, ratio: 0.1, deadband_fps: 1.0, corrections: 2, dv_mid_fps: 16.45, dv_total_fps: 19.09}
  - {table: IIb, case: pgncs_da, ratio: 0.1, deadband_fps: 2.0, corrections: 2, dv_mid_fps: 16.45, dv_total_fps: 19.09}
  - {table: IIb, case: pgncs_da, ratio: 0.1, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 16.97, dv_total_fps: 19.22}
  - {table: IIb, case: pgncs_da, ratio: 0.2, deadband_fps: 1.0, corrections: 4, dv_mid_fps: 17.79, dv_total_fps: 19.45}
  - {table: IIb, case: pgncs_da, ratio: 0.2, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 17.41, dv_total_fps: 19.22}
  - {table: IIb, case: pgncs_da, ratio: 0.2, deadband_fps: 3.0, corrections: null, dv_mid_fps: 15.34, dv_total_fps: 22.44}   # count printed as '1.2'
  - {table: IIb, case: pgncs_da, ratio: 0.3, deadband_fps: 1.0, corrections: 5, dv_mid_fps: 19.03, dv_total_fps: 20.72}
  - {table: IIb, case: pgncs_da, ratio: 0.3, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 17.4, dv_total_fps: 20.83}
  - {table: IIb, case: pgncs_da, ratio: 0.3, deadband_fps: 3.0, corrections: 3, dv_mid_fps: 18.35, dv_total_fps: 20.62}
  - {table: IIb, case: pgncs_da, ratio: 0.3, deadband_fps: 4.0, corrections: 3, dv_mid_fps: 19.54, dv_total_fps: 21.33}
  - {table: IIb, case: mit_da, ratio: 0.1, deadband_fps: 1.0, corrections: 2, dv_mid_fps: 20.65, dv_total_fps: 23.83}
  - {table: IIb, case: mit_da, ratio: 0.1, deadband_fps: 2.0, corrections: 2, dv_mid_fps: 20.65, dv_total_fps: 23.83}
  - {table: IIb, case: mit_da, ratio: 0.1, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 21.01, dv_total_fps: 23.79}
  - {table: IIb, case: mit_da, ratio: 0.2, deadband_fps: 1.0, corrections: 4, dv_mid_fps: 21.03, dv_total_fps: 22.7}
  - {table: IIb, case: mit_da, ratio: 0.2, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 20.58, dv_total_fps: 22.54}
  - {table: IIb, case: mit_da, ratio: 0.2, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 18.44, dv_total_fps: 26.76}
  - {table: IIb, case: mit_da, ratio: 0.2, deadband_fps: 4.0, corrections: 2, dv_mid_fps: 18.92, dv_total_fps: 25.59}
  - {table: IIb, case: mit_da, ratio: 0.3, deadband_fps: 1.0, corrections: 4, dv_mid_fps: 21.13, dv_total_fps: 23.76}
  - {table: IIb, case: mit_da, ratio: 0.3, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 20.1, dv_total_fps: 25.34}
  - {table: IIb, case: mit_da, ratio: 0.3, deadband_fps: 3.0, corrections: 3, dv_mid_fps: 21.06, dv_total_fps: 23.89}
  - {table: IIb, case: mit_da, ratio: 0.3, deadband_fps: 4.0, corrections: 3, dv_mid_fps: 22.2, dv_total_fps: 24.2}
  - {table: IIb, case: mit_da, ratio: 0.4, deadband_fps: 3.0, corrections: 3, dv_mid_fps: 21.62, dv_total_fps: 26.78}
  - {table: IIb, case: mit_da, ratio: 0.4, deadband_fps: 4.0, corrections: 2, dv_mid_fps: 18.92, dv_total_fps: 25.59}
  - {table: IIc, case: pgncs_da, ratio: 0.1, deadband_fps: 1.0, corrections: 2, dv_mid_fps: 15.9, dv_total_fps: 18.12}
  - {table: IIc, case: pgncs_da, ratio: 0.1, deadband_fps: 2.0, corrections: 2, dv_mid_fps: 15.9, dv_total_fps: 18.12}
  - {table: IIc, case: pgncs_da, ratio: 0.1, deadband_fps: 3.0, corrections: null, dv_mid_fps: 15.9, dv_total_fps: 18.12}   # count missing in the scan
  - {table: IIc, case: pgncs_da, ratio: 0.2, deadband_fps: 1.0, corrections: 3, dv_mid_fps: 15.88, dv_total_fps: 18.18}
  - {table: IIc, case: pgncs_da, ratio: 0.2, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 16.15, dv_total_fps: 18.12}
  - {table: IIc, case: pgncs_da, ratio: 0.2, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 14.16, dv_total_fps: 21.27}
  - {table: IIc, case: pgncs_da, ratio: 0.3, deadband_fps: 1.0, corrections: 3, dv_mid_fps: 16.56, dv_total_fps: 18.56}
  - {table: IIc, case: pgncs_da, ratio: 0.3, deadband_fps: 2.0, corrections: null, dv_mid_fps: 15.66, dv_total_fps: 18.46}   # count missing in the scan
  - {table: IIc, case: pgncs_da, ratio: 0.3, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 14.16, dv_total_fps: 21.27}
  - {table: IIc, case: mit_da, ratio: 0.1, deadband_fps: 1.0, corrections: 2, dv_mid_fps: 19.3, dv_total_fps: 21.67}
  - {table: IIc, case: mit_da, ratio: 0.1, deadband_fps: 2.0, corrections: 2, dv_mid_fps: 19.3, dv_total_fps: 21.67}
  - {table: IIc, case: mit_da, ratio: 0.1, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 19.3, dv_total_fps: 21.67}
  - {table: IIc, case: mit_da, ratio: 0.2, deadband_fps: 1.0, corrections: 3, dv_mid_fps: 18.8, dv_total_fps: 21}
  - {table: IIc, case: mit_da, ratio: 0.2, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 18.8, dv_total_fps: 21}
  - {table: IIc, case: mit_da, ratio: 0.2, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 16.67, dv_total_fps: 25.21}
  - {table: IIc, case: mit_da, ratio: 0.3, deadband_fps: 1.0, corrections: 4, dv_mid_fps: 19.25, dv_total_fps: 21}
  - {table: IIc, case: mit_da, ratio: 0.3, deadband_fps: 2.0, corrections: 3, dv_mid_fps: 18.08, dv_total_fps: 21.14}
  - {table: IIc, case: mit_da, ratio: 0.3, deadband_fps: 3.0, corrections: 2, dv_mid_fps: 16.29, dv_total_fps: 25.52}
performance:
  - {table: IIIa-1, case: mit_da, corrections: 3, dv_mid_fps: 28.16, dv_total_fps: 34.33, dispersion_ft: 165, dispersion_fps: 1, uncertainty_ft: 69, uncertainty_fps: 0.02}
  - {table: IIIa-1, case: pgncs_da, corrections: 3, dv_mid_fps: 23.71, dv_total_fps: 28.51, dispersion_ft: 163, dispersion_fps: 0.98, uncertainty_ft: 69, uncertainty_fps: 0.02}
  - {table: IIIa-1, case: pgncs_abh, corrections: 3, dv_mid_fps: 43.47, dv_total_fps: 56.53, dispersion_ft: 215, dispersion_fps: 1.4, uncertainty_ft: 70, uncertainty_fps: 0.02}
  - {table: IIIa-1, case: ags_da, corrections: 2, dv_mid_fps: 17.87, dv_total_fps: 30.84, dispersion_ft: 194, dispersion_fps: 1.23, uncertainty_ft: 69, uncertainty_fps: 0.02}
  - {table: IIIa-1, case: ags_abh, corrections: 3, dv_mid_fps: 51.62, dv_total_fps: 65.72, dispersion_ft: 260, dispersion_fps: 1.73, uncertainty_ft: 70, uncertainty_fps: null}
  - {table: IIIa-2, case: mit_da, corrections: 3, dv_mid_fps: 32.09, dv_total_fps: 37.84, dispersion_ft: 173, dispersion_fps: 1.03, uncertainty_ft: 81, uncertainty_fps: 0.03}
  - {table: IIIa-2, case: pgncs_da, corrections: 3, dv_mid_fps: 26.52, dv_total_fps: 31.48, dispersion_ft: 171, dispersion_fps: 1.01, uncertainty_ft: 81, uncertainty_fps: 0.03}
  - {table: IIIa-2, case: pgncs_abh, corrections: 3, dv_mid_fps: 47.63, dv_total_fps: 61.14, dispersion_ft: 222, dispersion_fps: 1.42, uncertainty_ft: 81, uncertainty_fps: 0.03}
  - {table: IIIa-2, case: ags_da, corrections: 2, dv_mid_fps: 19.1, dv_total_fps: 31.84, dispersion_ft: 199, dispersion_fps: 1.24, uncertainty_ft: 81, uncertainty_fps: 0.03}
  - {table: IIIa-2, case: ags_abh, corrections: null, dv_mid_fps: 54.87, dv_total_fps: 69.17, dispersion_ft: 265, dispersion_fps: 1.75, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIb-1, case: mit_da, corrections: 3, dv_mid_fps: 20.58, dv_total_fps: 22.57, dispersion_ft: 161, dispersion_fps: 0.95, uncertainty_ft: 102, uncertainty_fps: 0.2}
  - {table: IIIb-1, case: pgncs_da, corrections: 3, dv_mid_fps: 17.41, dv_total_fps: 19.26, dispersion_ft: 161, dispersion_fps: 0.95, uncertainty_ft: 102, uncertainty_fps: 0.2}
  - {table: IIIb-1, case: pgncs_abh, corrections: 3, dv_mid_fps: 37.68, dv_total_fps: 42.79, dispersion_ft: 194, dispersion_fps: 1.3, uncertainty_ft: 103, uncertainty_fps: 0.2}
  - {table: IIIb-1, case: ags_da, corrections: 3, dv_mid_fps: 18.13, dv_total_fps: 20.99, dispersion_ft: 175, dispersion_fps: 1.1, uncertainty_ft: 102, uncertainty_fps: 0.2}
  - {table: IIIb-1, case: ags_abh, corrections: 3, dv_mid_fps: 46.24, dv_total_fps: 56.47, dispersion_ft: 234, dispersion_fps: 1.68, uncertainty_ft: 104, uncertainty_fps: 0.2}
  - {table: IIIb-2, case: mit_da, corrections: 2, dv_mid_fps: 22.28, dv_total_fps: 27.54, dispersion_ft: 376, dispersion_fps: 1.09, uncertainty_ft: 346, uncertainty_fps: 0.39}
  - {table: IIIb-2, case: pgncs_da, corrections: 2, dv_mid_fps: 16.96, dv_total_fps: 20.27, dispersion_ft: 354, dispersion_fps: 1.05, uncertainty_ft: 324, uncertainty_fps: 0.36}
  - {table: IIIb-2, case: pgncs_abh, corrections: 3, dv_mid_fps: 46.01, dv_total_fps: 52.2, dispersion_ft: 387, dispersion_fps: 1.45, uncertainty_ft: 339, uncertainty_fps: 0.38}
  - {table: IIIb-2, case: ags_da, corrections: 2, dv_mid_fps: 17.21, dv_total_fps: 23.04, dispersion_ft: null, dispersion_fps: 1.18, uncertainty_ft: 324, uncertainty_fps: 0.36}
  - {table: IIIb-2, case: ags_abh, corrections: 3, dv_mid_fps: 48.71, dv_total_fps: 57.24, dispersion_ft: 403, dispersion_fps: 1.73, uncertainty_ft: 339, uncertainty_fps: 0.38}
  - {table: IIIc-1, case: mit_da, corrections: 3, dv_mid_fps: 20.58, dv_total_fps: 22.54, dispersion_ft: 266, dispersion_fps: 0.96, uncertainty_ft: 235, uncertainty_fps: 0.26}
  - {table: IIIc-1, case: pgncs_da, corrections: 3, dv_mid_fps: 17.41, dv_total_fps: 19.22, dispersion_ft: 266, dispersion_fps: 0.96, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIc-1, case: pgncs_abh, corrections: 3, dv_mid_fps: 37.68, dv_total_fps: 42.77, dispersion_ft: 288, dispersion_fps: 1.31, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIc-1, case: ags_da, corrections: 3, dv_mid_fps: 18.13, dv_total_fps: 20.95, dispersion_ft: 274, dispersion_fps: 1.11, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIc-1, case: ags_abh, corrections: 3, dv_mid_fps: 46.24, dv_total_fps: 56.45, dispersion_ft: 316, dispersion_fps: 1.69, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIc-2, case: mit_da, corrections: 2, dv_mid_fps: 22.28, dv_total_fps: 27.5, dispersion_ft: 459, dispersion_fps: 1.07, uncertainty_ft: 440, uncertainty_fps: 0.43}
  - {table: IIIc-2, case: pgncs_da, corrections: 2, dv_mid_fps: 16.96, dv_total_fps: 20.22, dispersion_ft: 442, dispersion_fps: 1.03, uncertainty_ft: 424, uncertainty_fps: 0.4}
  - {table: IIIc-2, case: pgncs_abh, corrections: 3, dv_mid_fps: 46.01, dv_total_fps: 52.15, dispersion_ft: 469, dispersion_fps: 1.44, uncertainty_ft: 435, uncertainty_fps: 0.42}
  - {table: IIIc-2, case: ags_da, corrections: 2, dv_mid_fps: 17.21, dv_total_fps: 23, dispersion_ft: 448, dispersion_fps: 1.17, uncertainty_ft: 424, uncertainty_fps: 0.41}
  - {table: IIIc-2, case: ags_abh, corrections: 3, dv_mid_fps: 48.71, dv_total_fps: 57.2, dispersion_ft: 483, dispersion_fps: 1.72, uncertainty_ft: 435, uncertainty_fps: null}
  - {table: IIId-1, case: mit_da, corrections: 3, dv_mid_fps: 21.94, dv_total_fps: null, dispersion_ft: 463, dispersion_fps: 1.01, uncertainty_ft: 446, uncertainty_fps: 0.4}
  - {table: IIId-1, case: pgncs_da, corrections: 3, dv_mid_fps: 18, dv_total_fps: 19.95, dispersion_ft: 405, dispersion_fps: 0.99, uncertainty_ft: 386, uncertainty_fps: 0.36}
  - {table: IIId-1, case: pgncs_abh, corrections: 3, dv_mid_fps: 38.89, dv_total_fps: 44.06, dispersion_ft: 455, dispersion_fps: 1.34, uncertainty_ft: 425, uncertainty_fps: 0.39}
  - {table: IIId-1, case: ags_da, corrections: 3, dv_mid_fps: 18.69, dv_total_fps: null, dispersion_ft: 410, dispersion_fps: 1.13, uncertainty_ft: 385, uncertainty_fps: 0.36}
  - {table: IIId-1, case: ags_abh, corrections: 3, dv_mid_fps: 48.38, dv_total_fps: 56.75, dispersion_ft: 475, dispersion_fps: null, uncertainty_ft: 428, uncertainty_fps: null}
  - {table: IIId-2, case: mit_da, corrections: 2, dv_mid_fps: 36.37, dv_total_fps: 39.56, dispersion_ft: 340, dispersion_fps: 3.01, uncertainty_ft: 340, uncertainty_fps: 2.79}
  - {table: IIId-2, case: pgncs_da, corrections: 1, dv_mid_fps: 17.5, dv_total_fps: 62.51, dispersion_ft: 340, dispersion_fps: 3.4, uncertainty_ft: 340, uncertainty_fps: 2.78}
  - {table: IIId-2, case: pgncs_abh, corrections: 2, dv_mid_fps: 53.3, dv_total_fps: 83.44, dispersion_ft: 341, dispersion_fps: 3.3, uncertainty_ft: 339, uncertainty_fps: 2.79}
  - {table: IIId-2, case: ags_da, corrections: 2, dv_mid_fps: 12.91, dv_total_fps: 58.3, dispersion_ft: 327, dispersion_fps: 3.37, uncertainty_ft: 326, uncertainty_fps: 2.7}
  - {table: IIId-2, case: ags_abh, corrections: null, dv_mid_fps: 62.53, dv_total_fps: 88.4, dispersion_ft: 339, dispersion_fps: 3.42, uncertainty_ft: 338, uncertainty_fps: 2.73}
  - {table: IIIe, case: pgncs_da, interval_s: 60.0, corrections: 3, dv_mid_fps: 16.96, dv_total_fps: 19.02, dispersion_ft: 405, dispersion_fps: 0.99, uncertainty_ft: 253, uncertainty_fps: 0.27}
  - {table: IIIe, case: ags_abh, interval_s: 60.0, corrections: 3, dv_mid_fps: 45.43, dv_total_fps: 53.92, dispersion_ft: 475, dispersion_fps: 1.7, uncertainty_ft: 301, uncertainty_fps: 0.31}
  - {table: IIIe, case: pgncs_da, interval_s: 120.0, corrections: 3, dv_mid_fps: 18, dv_total_fps: 19.95, dispersion_ft: null, dispersion_fps: null, uncertainty_ft: 386, uncertainty_fps: 0.36}
  - {table: IIIe, case: ags_abh, interval_s: 120.0, corrections: 3, dv_mid_fps: 48.38, dv_total_fps: 56.75, dispersion_ft: null, dispersion_fps: null, uncertainty_ft: 428, uncertainty_fps: 0.39}
  - {table: IIIe, case: pgncs_da, interval_s: 180.0, corrections: 3, dv_mid_fps: 18.02, dv_total_fps: 19.77, dispersion_ft: null, dispersion_fps: null, uncertainty_ft: 530, uncertainty_fps: 0.47}
  - {table: IIIe, case: ags_abh, interval_s: 180.0, corrections: 3, dv_mid_fps: 46.64, dv_total_fps: 55.04, dispersion_ft: null, dispersion_fps: null, uncertainty_ft: 575, uncertainty_fps: 0.51}
  - {table: IIIf-1, case: mit_da, corrections: 3, dv_mid_fps: 18.8, dv_total_fps: 21, dispersion_ft: 137, dispersion_fps: 0.95, uncertainty_ft: null, uncertainty_fps: 0.07}
  - {table: IIIf-1, case: pgncs_da, corrections: 3, dv_mid_fps: 16.15, dv_total_fps: 18.12, dispersion_ft: 133, dispersion_fps: 0.96, uncertainty_ft: null, uncertainty_fps: 0.05}
  - {table: IIIf-1, case: pgncs_abh, corrections: 4, dv_mid_fps: 37.12, dv_total_fps: 41.27, dispersion_ft: 173, dispersion_fps: 1.3, uncertainty_ft: null, uncertainty_fps: 0.06}
  - {table: IIIf-1, case: ags_da, corrections: 3, dv_mid_fps: 17.51, dv_total_fps: 20.34, dispersion_ft: 148, dispersion_fps: 1.1, uncertainty_ft: null, uncertainty_fps: 0.05}
  - {table: IIIf-1, case: ags_abh, corrections: 3, dv_mid_fps: 44.45, dv_total_fps: 52.59, dispersion_ft: 216, dispersion_fps: 1.67, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIf-2, case: mit_da, corrections: 3, dv_mid_fps: 36.1, dv_total_fps: 38.63, dispersion_ft: 218, dispersion_fps: 1.12, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIf-2, case: pgncs_da, corrections: 3, dv_mid_fps: 30.14, dv_total_fps: 32.36, dispersion_ft: 200, dispersion_fps: 1.08, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIf-2, case: pgncs_abh, corrections: 4, dv_mid_fps: 55.44, dv_total_fps: 60.23, dispersion_ft: 232, dispersion_fps: 1.39, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIf-2, case: ags_da, corrections: 3, dv_mid_fps: 27.36, dv_total_fps: 30.36, dispersion_ft: 209, dispersion_fps: 1.19, uncertainty_ft: null, uncertainty_fps: null}
  - {table: IIIf-2, case: ags_abh, corrections: 3, dv_mid_fps: 57.2, dv_total_fps: 66.37, dispersion_ft: 264, dispersion_fps: 1.73, uncertainty_ft: null, uncertainty_fps: null}
