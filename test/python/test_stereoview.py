#!/usr/bin/env python3
"""Python bindings of the stereoview module (cv2.stereoview), in OpenCV's python-test style.

Runs against the cv2 of an OpenCV build that holds the module (scripts/contrib_build.sh):
    PYTHONPATH=build-contrib/lib/python3 OPENCV_OPENCL_DEVICE=:CPU: python3 test/python/test_stereoview.py
Data: the Teddy pair bundled in data/teddy (im2 left, im6 right, im4 the centre view).
"""
import os
import unittest

import numpy as np
import cv2 as cv

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
TEDDY = os.path.join(ROOT, 'data', 'teddy')

# test/test_synthesis.cpp, MiddleburySynthesis.CentreViewNrmse: Teddy, inverse warping,
# aggregator "tr", 60 disparities, measured NRMSE 1.4489; the C++ bound is measured + 5 %.
TEDDY_INVERSE_TR_NRMSE = 1.4489 * 1.05
TEDDY_DISPARITIES = 60


def imread(name):
    img = cv.imread(os.path.join(TEDDY, name), cv.IMREAD_COLOR)
    if img is None:
        raise unittest.SkipTest('missing ' + os.path.join(TEDDY, name))
    return img


class StereoviewTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.left, cls.right, cls.centre = imread('im2.png'), imread('im6.png'), imread('im4.png')
        # small crops keep the per-aggregator calls short
        cls.small_left = np.ascontiguousarray(cls.left[100:196, 120:248])
        cls.small_right = np.ascontiguousarray(cls.right[100:196, 120:248])

    def test_module_is_there(self):
        self.assertTrue(hasattr(cv, 'stereoview'), 'cv2 was built without the stereoview module')

    def test_synthesize_teddy_centre_view(self):
        view = cv.stereoview.synthesize(self.left, self.right, s=0.5, aggregator='tr',
                                        mode=cv.stereoview.INVERSE_WARPING,
                                        numDisparities=TEDDY_DISPARITIES)
        self.assertEqual(view.shape, self.left.shape)
        self.assertEqual(view.dtype, np.uint8)
        nrmse = cv.stereoview.computeNRMSE(view, self.centre)
        self.assertLess(nrmse, TEDDY_INVERSE_TR_NRMSE)
        psnr = cv.stereoview.computePSNR(view, self.centre)
        self.assertGreater(psnr, 20.0)

    def test_view_synthesizer_with_each_aggregator(self):
        names = cv.stereoview.getCostAggregatorNames()
        self.assertGreaterEqual(len(names), 5)
        for name in names:
            with self.subTest(aggregator=name):
                agg = cv.stereoview.createCostAggregator(name)
                self.assertEqual(agg.getShortName(), name)
                synth = cv.stereoview.ViewSynthesizer_create(agg, cv.stereoview.INVERSE_WARPING, 16)
                view, disparity, holes = synth.synthesize(self.small_left, self.small_right, 0.5)
                self.assertEqual(view.shape, self.small_left.shape)
                self.assertEqual(disparity.dtype, np.float32)
                self.assertEqual(holes.dtype, np.uint8)
                self.assertEqual(disparity.shape, self.small_left.shape[:2])

    def test_synthesize_views(self):
        synth = cv.stereoview.ViewSynthesizer_create(cv.stereoview.createCostAggregator('sq'),
                                                     cv.stereoview.FORWARD_WARPING, 16)
        positions = [0.25, 0.5, 0.75]
        views = synth.synthesizeViews(self.small_left, self.small_right, positions)
        self.assertEqual(len(views), len(positions))
        for v in views:
            self.assertEqual(v.shape, self.small_left.shape)
        # the centre view of the batch is the one-view call's
        single, _, _ = synth.synthesize(self.small_left, self.small_right, 0.5)
        self.assertEqual(cv.norm(views[1], single, cv.NORM_INF), 0.0)

    def test_metrics(self):
        a = self.small_left
        self.assertEqual(cv.stereoview.computeNRMSE(a, a), 0.0)
        b = a.copy()
        b[0, 0] = 255 - b[0, 0]
        self.assertGreater(cv.stereoview.computeNRMSE(b, a), 0.0)
        self.assertGreater(cv.stereoview.computePSNR(b, a), 30.0)
        d = np.full(a.shape[:2], 5, np.float32)
        truth = d.copy()
        truth[:10] = 9
        rate = cv.stereoview.computeBadPixelRate(d, truth, 1.0)
        self.assertAlmostEqual(rate, 10.0 / a.shape[0], places=6)

    def test_umat_call(self):
        ul, ur = cv.UMat(self.small_left), cv.UMat(self.small_right)
        synth = cv.stereoview.ViewSynthesizer_create(cv.stereoview.createCostAggregator('sq'),
                                                     cv.stereoview.INVERSE_WARPING, 16)
        view, disparity, holes = synth.synthesize(ul, ur, 0.5)
        self.assertIsInstance(view, cv.UMat)
        mat_view, _, _ = synth.synthesize(self.small_left, self.small_right, 0.5)
        self.assertEqual(view.get().shape, mat_view.shape)
        # the device path matches the CPU path within the module's tolerance
        self.assertLess(cv.norm(view.get(), mat_view, cv.NORM_L1) / mat_view.size, 1.0)

    def test_disparity_first_back_end(self):
        # a constant, partly unknown disparity: the renderer's options and the view fill of
        # HoleHandler through the bindings
        d = np.full(self.small_left.shape[:2], 8, np.float32)
        d[:, :4] = -1  # unknown: takes the background neighbour (setFillInvalid, default on)
        w = cv.stereoview.DisparityFirstWarper_create()
        self.assertTrue(w.getFillInvalid())
        w.setPhotometricHoles(True)
        self.assertTrue(w.getPhotometricHoles())
        self.assertEqual(w.getMixedPixelThreshold(), 6.0)  # mixed pixels at depth edges dropped
        w.setMixedPixelThreshold(0.0)
        self.assertEqual(w.getMixedPixelThreshold(), 0.0)
        with self.assertRaises(cv.error) as ctx:
            w.setMixedPixelThreshold(-1.0)
        self.assertIn('mixedPixelThreshold', str(ctx.exception))
        w.setMixedPixelThreshold(6.0)
        # without D1: the colour test of the right camera's map made from D0
        self.assertEqual(w.getRightConsistencyThreshold(), 15.0)
        with self.assertRaises(cv.error) as ctx:
            w.setRightConsistencyThreshold(float('nan'))
        self.assertIn('rightConsistencyThreshold', str(ctx.exception))
        view, holes, vd = w.warp(self.small_left, self.small_right, d, d, 0.5)
        self.assertEqual(view.shape, self.small_left.shape)
        self.assertGreater(np.count_nonzero(holes), 0)  # a wrong disparity: photometric holes
        hh = cv.stereoview.HoleHandler_create()
        self.assertEqual(hh.getFillMethod(), cv.stereoview.HoleHandler_FILL_FROM_CAMERAS)
        hh.setFillMethod(cv.stereoview.HoleHandler_FILL_FROM_VIEW_BACKGROUND)
        self.assertEqual(hh.getFillMethod(), cv.stereoview.HoleHandler_FILL_FROM_VIEW_BACKGROUND)
        filled, vd2 = hh.handle(self.small_left, self.small_right, 0.5, view, holes, vd)
        self.assertTrue(np.all(vd2 >= 0))  # every hole got a disparity
        with self.assertRaises(cv.error) as ctx:
            hh.setFillMethod(7)
        self.assertIn('fillMethod', str(ctx.exception))

    def test_boundary_smoothing(self):
        # a view without holes over a depth step at column 10: only columns 8..11 change
        self.assertTrue(cv.stereoview.ViewSynthesizer_create().getBoundarySmoothing())
        hh = cv.stereoview.HoleHandler_create()
        self.assertFalse(hh.getBoundarySmoothing())
        hh.setBoundarySmoothing(True)
        rng = np.random.default_rng(7)
        view = rng.integers(0, 256, (24, 32, 3), dtype=np.uint8)
        d = np.full((24, 32), 8, np.float32)
        d[:, 10:] = 16
        holes = np.zeros((24, 32), np.uint8)
        out, _ = hh.handle(view, view, 0.5, view.copy(), holes, d.copy())
        changed = np.any(out != view, axis=2)
        self.assertGreater(np.count_nonzero(changed[:, 8:12]), 24)
        self.assertEqual(np.count_nonzero(changed[:, :8]) + np.count_nonzero(changed[:, 12:]), 0)

    def test_semi_global_derivative_cost(self):
        sgm = cv.stereoview.SemiGlobalAggregator_create()
        self.assertEqual(sgm.getCostMemoryLimit(), 64.0)  # the 8-bit cost of small volumes kept between passes
        self.assertEqual(sgm.getDerivativeWeight(), 0.5)
        self.assertEqual(sgm.getDerivativeTruncation(), 3)
        sgm.setDerivativeWeight(0.0)  # the TAD alone
        est = cv.stereoview.DisparityEstimator_create(sgm, 16)
        d_tad = est.compute(self.small_left, self.small_right, s=0.0)
        sgm.setDerivativeWeight(1.0)
        d_der = est.compute(self.small_left, self.small_right, s=0.0)
        self.assertEqual(d_tad.shape, self.small_left.shape[:2])
        self.assertGreater(np.count_nonzero(d_tad != d_der), 0)  # the weight reaches the cost
        with self.assertRaises(cv.error) as ctx:
            sgm.setDerivativeWeight(1.5)
        self.assertIn('derivativeWeight', str(ctx.exception))

    def test_front_end_derivative_term(self):
        est = cv.stereoview.DisparityEstimator_create(cv.stereoview.createCostAggregator('tr'), 16)
        self.assertEqual(est.getDerivativeWeight(), 0.0)  # the paper's TAD
        self.assertEqual(est.getDerivativeTruncation(), 2)
        d_tad = est.compute(self.small_left, self.small_right, s=0.0)
        est.setDerivativeWeight(0.5)
        d_der = est.compute(self.small_left, self.small_right, s=0.0)
        self.assertGreater(np.count_nonzero(d_tad != d_der), 0)
        synth = cv.stereoview.ViewSynthesizer_create(cv.stereoview.createCostAggregator('tr'),
                                                     cv.stereoview.DISPARITY_FIRST_WARPING, 16)
        self.assertEqual(synth.getDerivativeWeight(), 0.5)

    def test_adaptive_weights_band_form(self):
        whole = cv.stereoview.AdaptiveWeightsAggregator_create(9)
        self.assertEqual(whole.getWeightMemoryLimit(), 64.0)
        band = cv.stereoview.AdaptiveWeightsAggregator_create(9)
        band.setWeightMemoryLimit(0.0)  # the weights of every band made per call
        d_whole = cv.stereoview.DisparityEstimator_create(whole, 16).compute(self.small_left, self.small_right, s=0.5)
        d_band = cv.stereoview.DisparityEstimator_create(band, 16).compute(self.small_left, self.small_right, s=0.5)
        self.assertTrue(np.array_equal(d_whole, d_band))
        with self.assertRaises(cv.error) as ctx:
            band.setWeightMemoryLimit(-1.0)
        self.assertIn('weightMemoryLimit', str(ctx.exception))

    def test_bad_argument_raises_cv_error(self):
        with self.assertRaises(cv.error) as ctx:
            cv.stereoview.synthesize(self.small_left, self.small_right, s=1.5)
        self.assertIn('s = 1.5', str(ctx.exception))
        self.assertIn('is outside [0, 1]', str(ctx.exception))
        with self.assertRaises(cv.error) as ctx:
            cv.stereoview.createCostAggregator('nope')
        self.assertIn('nope', str(ctx.exception))


if __name__ == '__main__':
    unittest.main()
