/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Decimal text to double without strtod, for the point reader. */
#include <float.h>
#include <limits.h>
#include <stdint.h>
#include <string.h>

#include "decimal.h"

/* ---- decimal to double without strtod ---------------------------------------------------
 *
 * glibc's strtod spends about 200 ns on a 17-digit number, which alone would
 * take most of the time budget for a large file.  Plain decimal tokens with at
 * most 19 significant digits are converted here by the Eisel-Lemire method
 * (D. Lemire, "Number parsing at a gigabyte per second", SPE 51, 2021; no
 * fallback is needed for exact 64-bit significands: N. Mushtak and D. Lemire,
 * "Fast number parsing without fallback", SPE 53, 2023), which is correctly
 * rounded like strtod.  Everything else (more digits, exponents outside the
 * table, nan, inf, hex, garbage) goes to strtod, so strtod stays the reference
 * for what counts as a number.  The fast path is also independent of the
 * locale's decimal point, which data files do not follow. */

#if FLT_RADIX == 2 && DBL_MANT_DIG == 53 && DBL_MAX_EXP == 1024 && DBL_MIN_EXP == -1021

/* The table stops at 10^-128 and 10^127: then w * 10^q with 1 <= w < 2^64 is
 * always a normal finite double, so neither subnormals nor overflow need
 * handling here; rarer exponents take the strtod path. */
#define POW5_QMIN (-128)
#define POW5_QMAX 127

/* 128-bit approximations of 5^q, high word first, made with exact integer
 * arithmetic: for q >= 0, 5^q scaled by a power of two into [2^127, 2^128)
 * and truncated; for q < 0, with z the bit length of 5^-q, floor(2^b / 5^-q) + 1
 * for b = z + 127 (q >= -17) or b = 2z + 64, scaled and truncated likewise. */
static const uint64_t pow5_128[POW5_QMAX - POW5_QMIN + 1][2] = {
  {0xddd0467c64bce4a0u, 0xac7cb3f6d05ddbdeu}, /* -128 */
  {0x8aa22c0dbef60ee4u, 0x6bcdf07a423aa96bu}, /* -127 */
  {0xad4ab7112eb3929du, 0x86c16c98d2c953c6u}, /* -126 */
  {0xd89d64d57a607744u, 0xe871c7bf077ba8b7u}, /* -125 */
  {0x87625f056c7c4a8bu, 0x11471cd764ad4972u}, /* -124 */
  {0xa93af6c6c79b5d2du, 0xd598e40d3dd89bcfu}, /* -123 */
  {0xd389b47879823479u, 0x4aff1d108d4ec2c3u}, /* -122 */
  {0x843610cb4bf160cbu, 0xcedf722a585139bau}, /* -121 */
  {0xa54394fe1eedb8feu, 0xc2974eb4ee658828u}, /* -120 */
  {0xce947a3da6a9273eu, 0x733d226229feea32u}, /* -119 */
  {0x811ccc668829b887u, 0x0806357d5a3f525fu}, /* -118 */
  {0xa163ff802a3426a8u, 0xca07c2dcb0cf26f7u}, /* -117 */
  {0xc9bcff6034c13052u, 0xfc89b393dd02f0b5u}, /* -116 */
  {0xfc2c3f3841f17c67u, 0xbbac2078d443ace2u}, /* -115 */
  {0x9d9ba7832936edc0u, 0xd54b944b84aa4c0du}, /* -114 */
  {0xc5029163f384a931u, 0x0a9e795e65d4df11u}, /* -113 */
  {0xf64335bcf065d37du, 0x4d4617b5ff4a16d5u}, /* -112 */
  {0x99ea0196163fa42eu, 0x504bced1bf8e4e45u}, /* -111 */
  {0xc06481fb9bcf8d39u, 0xe45ec2862f71e1d6u}, /* -110 */
  {0xf07da27a82c37088u, 0x5d767327bb4e5a4cu}, /* -109 */
  {0x964e858c91ba2655u, 0x3a6a07f8d510f86fu}, /* -108 */
  {0xbbe226efb628afeau, 0x890489f70a55368bu}, /* -107 */
  {0xeadab0aba3b2dbe5u, 0x2b45ac74ccea842eu}, /* -106 */
  {0x92c8ae6b464fc96fu, 0x3b0b8bc90012929du}, /* -105 */
  {0xb77ada0617e3bbcbu, 0x09ce6ebb40173744u}, /* -104 */
  {0xe55990879ddcaabdu, 0xcc420a6a101d0515u}, /* -103 */
  {0x8f57fa54c2a9eab6u, 0x9fa946824a12232du}, /* -102 */
  {0xb32df8e9f3546564u, 0x47939822dc96abf9u}, /* -101 */
  {0xdff9772470297ebdu, 0x59787e2b93bc56f7u}, /* -100 */
  {0x8bfbea76c619ef36u, 0x57eb4edb3c55b65au}, /* -99 */
  {0xaefae51477a06b03u, 0xede622920b6b23f1u}, /* -98 */
  {0xdab99e59958885c4u, 0xe95fab368e45ecedu}, /* -97 */
  {0x88b402f7fd75539bu, 0x11dbcb0218ebb414u}, /* -96 */
  {0xaae103b5fcd2a881u, 0xd652bdc29f26a119u}, /* -95 */
  {0xd59944a37c0752a2u, 0x4be76d3346f0495fu}, /* -94 */
  {0x857fcae62d8493a5u, 0x6f70a4400c562ddbu}, /* -93 */
  {0xa6dfbd9fb8e5b88eu, 0xcb4ccd500f6bb952u}, /* -92 */
  {0xd097ad07a71f26b2u, 0x7e2000a41346a7a7u}, /* -91 */
  {0x825ecc24c873782fu, 0x8ed400668c0c28c8u}, /* -90 */
  {0xa2f67f2dfa90563bu, 0x728900802f0f32fau}, /* -89 */
  {0xcbb41ef979346bcau, 0x4f2b40a03ad2ffb9u}, /* -88 */
  {0xfea126b7d78186bcu, 0xe2f610c84987bfa8u}, /* -87 */
  {0x9f24b832e6b0f436u, 0x0dd9ca7d2df4d7c9u}, /* -86 */
  {0xc6ede63fa05d3143u, 0x91503d1c79720dbbu}, /* -85 */
  {0xf8a95fcf88747d94u, 0x75a44c6397ce912au}, /* -84 */
  {0x9b69dbe1b548ce7cu, 0xc986afbe3ee11abau}, /* -83 */
  {0xc24452da229b021bu, 0xfbe85badce996168u}, /* -82 */
  {0xf2d56790ab41c2a2u, 0xfae27299423fb9c3u}, /* -81 */
  {0x97c560ba6b0919a5u, 0xdccd879fc967d41au}, /* -80 */
  {0xbdb6b8e905cb600fu, 0x5400e987bbc1c920u}, /* -79 */
  {0xed246723473e3813u, 0x290123e9aab23b68u}, /* -78 */
  {0x9436c0760c86e30bu, 0xf9a0b6720aaf6521u}, /* -77 */
  {0xb94470938fa89bceu, 0xf808e40e8d5b3e69u}, /* -76 */
  {0xe7958cb87392c2c2u, 0xb60b1d1230b20e04u}, /* -75 */
  {0x90bd77f3483bb9b9u, 0xb1c6f22b5e6f48c2u}, /* -74 */
  {0xb4ecd5f01a4aa828u, 0x1e38aeb6360b1af3u}, /* -73 */
  {0xe2280b6c20dd5232u, 0x25c6da63c38de1b0u}, /* -72 */
  {0x8d590723948a535fu, 0x579c487e5a38ad0eu}, /* -71 */
  {0xb0af48ec79ace837u, 0x2d835a9df0c6d851u}, /* -70 */
  {0xdcdb1b2798182244u, 0xf8e431456cf88e65u}, /* -69 */
  {0x8a08f0f8bf0f156bu, 0x1b8e9ecb641b58ffu}, /* -68 */
  {0xac8b2d36eed2dac5u, 0xe272467e3d222f3fu}, /* -67 */
  {0xd7adf884aa879177u, 0x5b0ed81dcc6abb0fu}, /* -66 */
  {0x86ccbb52ea94baeau, 0x98e947129fc2b4e9u}, /* -65 */
  {0xa87fea27a539e9a5u, 0x3f2398d747b36224u}, /* -64 */
  {0xd29fe4b18e88640eu, 0x8eec7f0d19a03aadu}, /* -63 */
  {0x83a3eeeef9153e89u, 0x1953cf68300424acu}, /* -62 */
  {0xa48ceaaab75a8e2bu, 0x5fa8c3423c052dd7u}, /* -61 */
  {0xcdb02555653131b6u, 0x3792f412cb06794du}, /* -60 */
  {0x808e17555f3ebf11u, 0xe2bbd88bbee40bd0u}, /* -59 */
  {0xa0b19d2ab70e6ed6u, 0x5b6aceaeae9d0ec4u}, /* -58 */
  {0xc8de047564d20a8bu, 0xf245825a5a445275u}, /* -57 */
  {0xfb158592be068d2eu, 0xeed6e2f0f0d56712u}, /* -56 */
  {0x9ced737bb6c4183du, 0x55464dd69685606bu}, /* -55 */
  {0xc428d05aa4751e4cu, 0xaa97e14c3c26b886u}, /* -54 */
  {0xf53304714d9265dfu, 0xd53dd99f4b3066a8u}, /* -53 */
  {0x993fe2c6d07b7fabu, 0xe546a8038efe4029u}, /* -52 */
  {0xbf8fdb78849a5f96u, 0xde98520472bdd033u}, /* -51 */
  {0xef73d256a5c0f77cu, 0x963e66858f6d4440u}, /* -50 */
  {0x95a8637627989aadu, 0xdde7001379a44aa8u}, /* -49 */
  {0xbb127c53b17ec159u, 0x5560c018580d5d52u}, /* -48 */
  {0xe9d71b689dde71afu, 0xaab8f01e6e10b4a6u}, /* -47 */
  {0x9226712162ab070du, 0xcab3961304ca70e8u}, /* -46 */
  {0xb6b00d69bb55c8d1u, 0x3d607b97c5fd0d22u}, /* -45 */
  {0xe45c10c42a2b3b05u, 0x8cb89a7db77c506au}, /* -44 */
  {0x8eb98a7a9a5b04e3u, 0x77f3608e92adb242u}, /* -43 */
  {0xb267ed1940f1c61cu, 0x55f038b237591ed3u}, /* -42 */
  {0xdf01e85f912e37a3u, 0x6b6c46dec52f6688u}, /* -41 */
  {0x8b61313bbabce2c6u, 0x2323ac4b3b3da015u}, /* -40 */
  {0xae397d8aa96c1b77u, 0xabec975e0a0d081au}, /* -39 */
  {0xd9c7dced53c72255u, 0x96e7bd358c904a21u}, /* -38 */
  {0x881cea14545c7575u, 0x7e50d64177da2e54u}, /* -37 */
  {0xaa242499697392d2u, 0xdde50bd1d5d0b9e9u}, /* -36 */
  {0xd4ad2dbfc3d07787u, 0x955e4ec64b44e864u}, /* -35 */
  {0x84ec3c97da624ab4u, 0xbd5af13bef0b113eu}, /* -34 */
  {0xa6274bbdd0fadd61u, 0xecb1ad8aeacdd58eu}, /* -33 */
  {0xcfb11ead453994bau, 0x67de18eda5814af2u}, /* -32 */
  {0x81ceb32c4b43fcf4u, 0x80eacf948770ced7u}, /* -31 */
  {0xa2425ff75e14fc31u, 0xa1258379a94d028du}, /* -30 */
  {0xcad2f7f5359a3b3eu, 0x096ee45813a04330u}, /* -29 */
  {0xfd87b5f28300ca0du, 0x8bca9d6e188853fcu}, /* -28 */
  {0x9e74d1b791e07e48u, 0x775ea264cf55347eu}, /* -27 */
  {0xc612062576589ddau, 0x95364afe032a81a0u}, /* -26 */
  {0xf79687aed3eec551u, 0x3a83ddbd83f52210u}, /* -25 */
  {0x9abe14cd44753b52u, 0xc4926a9672793580u}, /* -24 */
  {0xc16d9a0095928a27u, 0x75b7053c0f178400u}, /* -23 */
  {0xf1c90080baf72cb1u, 0x5324c68b12dd6800u}, /* -22 */
  {0x971da05074da7beeu, 0xd3f6fc16ebca8000u}, /* -21 */
  {0xbce5086492111aeau, 0x88f4bb1ca6bd0000u}, /* -20 */
  {0xec1e4a7db69561a5u, 0x2b31e9e3d0700000u}, /* -19 */
  {0x9392ee8e921d5d07u, 0x3aff322e62600000u}, /* -18 */
  {0xb877aa3236a4b449u, 0x09befeb9fad487c3u}, /* -17 */
  {0xe69594bec44de15bu, 0x4c2ebe687989a9b4u}, /* -16 */
  {0x901d7cf73ab0acd9u, 0x0f9d37014bf60a11u}, /* -15 */
  {0xb424dc35095cd80fu, 0x538484c19ef38c95u}, /* -14 */
  {0xe12e13424bb40e13u, 0x2865a5f206b06fbau}, /* -13 */
  {0x8cbccc096f5088cbu, 0xf93f87b7442e45d4u}, /* -12 */
  {0xafebff0bcb24aafeu, 0xf78f69a51539d749u}, /* -11 */
  {0xdbe6fecebdedd5beu, 0xb573440e5a884d1cu}, /* -10 */
  {0x89705f4136b4a597u, 0x31680a88f8953031u}, /* -9 */
  {0xabcc77118461cefcu, 0xfdc20d2b36ba7c3eu}, /* -8 */
  {0xd6bf94d5e57a42bcu, 0x3d32907604691b4du}, /* -7 */
  {0x8637bd05af6c69b5u, 0xa63f9a49c2c1b110u}, /* -6 */
  {0xa7c5ac471b478423u, 0x0fcf80dc33721d54u}, /* -5 */
  {0xd1b71758e219652bu, 0xd3c36113404ea4a9u}, /* -4 */
  {0x83126e978d4fdf3bu, 0x645a1cac083126eau}, /* -3 */
  {0xa3d70a3d70a3d70au, 0x3d70a3d70a3d70a4u}, /* -2 */
  {0xccccccccccccccccu, 0xcccccccccccccccdu}, /* -1 */
  {0x8000000000000000u, 0x0000000000000000u}, /* 0 */
  {0xa000000000000000u, 0x0000000000000000u}, /* 1 */
  {0xc800000000000000u, 0x0000000000000000u}, /* 2 */
  {0xfa00000000000000u, 0x0000000000000000u}, /* 3 */
  {0x9c40000000000000u, 0x0000000000000000u}, /* 4 */
  {0xc350000000000000u, 0x0000000000000000u}, /* 5 */
  {0xf424000000000000u, 0x0000000000000000u}, /* 6 */
  {0x9896800000000000u, 0x0000000000000000u}, /* 7 */
  {0xbebc200000000000u, 0x0000000000000000u}, /* 8 */
  {0xee6b280000000000u, 0x0000000000000000u}, /* 9 */
  {0x9502f90000000000u, 0x0000000000000000u}, /* 10 */
  {0xba43b74000000000u, 0x0000000000000000u}, /* 11 */
  {0xe8d4a51000000000u, 0x0000000000000000u}, /* 12 */
  {0x9184e72a00000000u, 0x0000000000000000u}, /* 13 */
  {0xb5e620f480000000u, 0x0000000000000000u}, /* 14 */
  {0xe35fa931a0000000u, 0x0000000000000000u}, /* 15 */
  {0x8e1bc9bf04000000u, 0x0000000000000000u}, /* 16 */
  {0xb1a2bc2ec5000000u, 0x0000000000000000u}, /* 17 */
  {0xde0b6b3a76400000u, 0x0000000000000000u}, /* 18 */
  {0x8ac7230489e80000u, 0x0000000000000000u}, /* 19 */
  {0xad78ebc5ac620000u, 0x0000000000000000u}, /* 20 */
  {0xd8d726b7177a8000u, 0x0000000000000000u}, /* 21 */
  {0x878678326eac9000u, 0x0000000000000000u}, /* 22 */
  {0xa968163f0a57b400u, 0x0000000000000000u}, /* 23 */
  {0xd3c21bcecceda100u, 0x0000000000000000u}, /* 24 */
  {0x84595161401484a0u, 0x0000000000000000u}, /* 25 */
  {0xa56fa5b99019a5c8u, 0x0000000000000000u}, /* 26 */
  {0xcecb8f27f4200f3au, 0x0000000000000000u}, /* 27 */
  {0x813f3978f8940984u, 0x4000000000000000u}, /* 28 */
  {0xa18f07d736b90be5u, 0x5000000000000000u}, /* 29 */
  {0xc9f2c9cd04674edeu, 0xa400000000000000u}, /* 30 */
  {0xfc6f7c4045812296u, 0x4d00000000000000u}, /* 31 */
  {0x9dc5ada82b70b59du, 0xf020000000000000u}, /* 32 */
  {0xc5371912364ce305u, 0x6c28000000000000u}, /* 33 */
  {0xf684df56c3e01bc6u, 0xc732000000000000u}, /* 34 */
  {0x9a130b963a6c115cu, 0x3c7f400000000000u}, /* 35 */
  {0xc097ce7bc90715b3u, 0x4b9f100000000000u}, /* 36 */
  {0xf0bdc21abb48db20u, 0x1e86d40000000000u}, /* 37 */
  {0x96769950b50d88f4u, 0x1314448000000000u}, /* 38 */
  {0xbc143fa4e250eb31u, 0x17d955a000000000u}, /* 39 */
  {0xeb194f8e1ae525fdu, 0x5dcfab0800000000u}, /* 40 */
  {0x92efd1b8d0cf37beu, 0x5aa1cae500000000u}, /* 41 */
  {0xb7abc627050305adu, 0xf14a3d9e40000000u}, /* 42 */
  {0xe596b7b0c643c719u, 0x6d9ccd05d0000000u}, /* 43 */
  {0x8f7e32ce7bea5c6fu, 0xe4820023a2000000u}, /* 44 */
  {0xb35dbf821ae4f38bu, 0xdda2802c8a800000u}, /* 45 */
  {0xe0352f62a19e306eu, 0xd50b2037ad200000u}, /* 46 */
  {0x8c213d9da502de45u, 0x4526f422cc340000u}, /* 47 */
  {0xaf298d050e4395d6u, 0x9670b12b7f410000u}, /* 48 */
  {0xdaf3f04651d47b4cu, 0x3c0cdd765f114000u}, /* 49 */
  {0x88d8762bf324cd0fu, 0xa5880a69fb6ac800u}, /* 50 */
  {0xab0e93b6efee0053u, 0x8eea0d047a457a00u}, /* 51 */
  {0xd5d238a4abe98068u, 0x72a4904598d6d880u}, /* 52 */
  {0x85a36366eb71f041u, 0x47a6da2b7f864750u}, /* 53 */
  {0xa70c3c40a64e6c51u, 0x999090b65f67d924u}, /* 54 */
  {0xd0cf4b50cfe20765u, 0xfff4b4e3f741cf6du}, /* 55 */
  {0x82818f1281ed449fu, 0xbff8f10e7a8921a4u}, /* 56 */
  {0xa321f2d7226895c7u, 0xaff72d52192b6a0du}, /* 57 */
  {0xcbea6f8ceb02bb39u, 0x9bf4f8a69f764490u}, /* 58 */
  {0xfee50b7025c36a08u, 0x02f236d04753d5b4u}, /* 59 */
  {0x9f4f2726179a2245u, 0x01d762422c946590u}, /* 60 */
  {0xc722f0ef9d80aad6u, 0x424d3ad2b7b97ef5u}, /* 61 */
  {0xf8ebad2b84e0d58bu, 0xd2e0898765a7deb2u}, /* 62 */
  {0x9b934c3b330c8577u, 0x63cc55f49f88eb2fu}, /* 63 */
  {0xc2781f49ffcfa6d5u, 0x3cbf6b71c76b25fbu}, /* 64 */
  {0xf316271c7fc3908au, 0x8bef464e3945ef7au}, /* 65 */
  {0x97edd871cfda3a56u, 0x97758bf0e3cbb5acu}, /* 66 */
  {0xbde94e8e43d0c8ecu, 0x3d52eeed1cbea317u}, /* 67 */
  {0xed63a231d4c4fb27u, 0x4ca7aaa863ee4bddu}, /* 68 */
  {0x945e455f24fb1cf8u, 0x8fe8caa93e74ef6au}, /* 69 */
  {0xb975d6b6ee39e436u, 0xb3e2fd538e122b44u}, /* 70 */
  {0xe7d34c64a9c85d44u, 0x60dbbca87196b616u}, /* 71 */
  {0x90e40fbeea1d3a4au, 0xbc8955e946fe31cdu}, /* 72 */
  {0xb51d13aea4a488ddu, 0x6babab6398bdbe41u}, /* 73 */
  {0xe264589a4dcdab14u, 0xc696963c7eed2dd1u}, /* 74 */
  {0x8d7eb76070a08aecu, 0xfc1e1de5cf543ca2u}, /* 75 */
  {0xb0de65388cc8ada8u, 0x3b25a55f43294bcbu}, /* 76 */
  {0xdd15fe86affad912u, 0x49ef0eb713f39ebeu}, /* 77 */
  {0x8a2dbf142dfcc7abu, 0x6e3569326c784337u}, /* 78 */
  {0xacb92ed9397bf996u, 0x49c2c37f07965404u}, /* 79 */
  {0xd7e77a8f87daf7fbu, 0xdc33745ec97be906u}, /* 80 */
  {0x86f0ac99b4e8dafdu, 0x69a028bb3ded71a3u}, /* 81 */
  {0xa8acd7c0222311bcu, 0xc40832ea0d68ce0cu}, /* 82 */
  {0xd2d80db02aabd62bu, 0xf50a3fa490c30190u}, /* 83 */
  {0x83c7088e1aab65dbu, 0x792667c6da79e0fau}, /* 84 */
  {0xa4b8cab1a1563f52u, 0x577001b891185938u}, /* 85 */
  {0xcde6fd5e09abcf26u, 0xed4c0226b55e6f86u}, /* 86 */
  {0x80b05e5ac60b6178u, 0x544f8158315b05b4u}, /* 87 */
  {0xa0dc75f1778e39d6u, 0x696361ae3db1c721u}, /* 88 */
  {0xc913936dd571c84cu, 0x03bc3a19cd1e38e9u}, /* 89 */
  {0xfb5878494ace3a5fu, 0x04ab48a04065c723u}, /* 90 */
  {0x9d174b2dcec0e47bu, 0x62eb0d64283f9c76u}, /* 91 */
  {0xc45d1df942711d9au, 0x3ba5d0bd324f8394u}, /* 92 */
  {0xf5746577930d6500u, 0xca8f44ec7ee36479u}, /* 93 */
  {0x9968bf6abbe85f20u, 0x7e998b13cf4e1ecbu}, /* 94 */
  {0xbfc2ef456ae276e8u, 0x9e3fedd8c321a67eu}, /* 95 */
  {0xefb3ab16c59b14a2u, 0xc5cfe94ef3ea101eu}, /* 96 */
  {0x95d04aee3b80ece5u, 0xbba1f1d158724a12u}, /* 97 */
  {0xbb445da9ca61281fu, 0x2a8a6e45ae8edc97u}, /* 98 */
  {0xea1575143cf97226u, 0xf52d09d71a3293bdu}, /* 99 */
  {0x924d692ca61be758u, 0x593c2626705f9c56u}, /* 100 */
  {0xb6e0c377cfa2e12eu, 0x6f8b2fb00c77836cu}, /* 101 */
  {0xe498f455c38b997au, 0x0b6dfb9c0f956447u}, /* 102 */
  {0x8edf98b59a373fecu, 0x4724bd4189bd5eacu}, /* 103 */
  {0xb2977ee300c50fe7u, 0x58edec91ec2cb657u}, /* 104 */
  {0xdf3d5e9bc0f653e1u, 0x2f2967b66737e3edu}, /* 105 */
  {0x8b865b215899f46cu, 0xbd79e0d20082ee74u}, /* 106 */
  {0xae67f1e9aec07187u, 0xecd8590680a3aa11u}, /* 107 */
  {0xda01ee641a708de9u, 0xe80e6f4820cc9495u}, /* 108 */
  {0x884134fe908658b2u, 0x3109058d147fdcddu}, /* 109 */
  {0xaa51823e34a7eedeu, 0xbd4b46f0599fd415u}, /* 110 */
  {0xd4e5e2cdc1d1ea96u, 0x6c9e18ac7007c91au}, /* 111 */
  {0x850fadc09923329eu, 0x03e2cf6bc604ddb0u}, /* 112 */
  {0xa6539930bf6bff45u, 0x84db8346b786151cu}, /* 113 */
  {0xcfe87f7cef46ff16u, 0xe612641865679a63u}, /* 114 */
  {0x81f14fae158c5f6eu, 0x4fcb7e8f3f60c07eu}, /* 115 */
  {0xa26da3999aef7749u, 0xe3be5e330f38f09du}, /* 116 */
  {0xcb090c8001ab551cu, 0x5cadf5bfd3072cc5u}, /* 117 */
  {0xfdcb4fa002162a63u, 0x73d9732fc7c8f7f6u}, /* 118 */
  {0x9e9f11c4014dda7eu, 0x2867e7fddcdd9afau}, /* 119 */
  {0xc646d63501a1511du, 0xb281e1fd541501b8u}, /* 120 */
  {0xf7d88bc24209a565u, 0x1f225a7ca91a4226u}, /* 121 */
  {0x9ae757596946075fu, 0x3375788de9b06958u}, /* 122 */
  {0xc1a12d2fc3978937u, 0x0052d6b1641c83aeu}, /* 123 */
  {0xf209787bb47d6b84u, 0xc0678c5dbd23a49au}, /* 124 */
  {0x9745eb4d50ce6332u, 0xf840b7ba963646e0u}, /* 125 */
  {0xbd176620a501fbffu, 0xb650e5a93bc3d898u}, /* 126 */
  {0xec5d3fa8ce427affu, 0xa3e51f138ab4cebeu}, /* 127 */
};

static void mul_64x64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
#if defined(__SIZEOF_INT128__)
  __extension__ typedef unsigned __int128 u128;
  u128 p = (u128)a * b;
  *hi = (uint64_t)(p >> 64);
  *lo = (uint64_t)p;
#else
  uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
  uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10;
  *lo = (mid << 32) | (uint32_t)p00;
  *hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
#endif
}

static int clz64(uint64_t v)
{
#if defined(__GNUC__) && ULLONG_MAX == UINT64_MAX
  return __builtin_clzll(v);
#else
  int n = 0;
  while (!(v & (UINT64_C(1) << 63))) {
    v <<= 1;
    n++;
  }
  return n;
#endif
}

/* floor(q * log2(5)) + q for |q| < 350, without relying on how >> treats negatives. */
static int floor_log2_pow10(int q)
{
  long a = 217706L * q;
  return (int)(a >= 0 ? a / 65536 : -((-a + 65535) / 65536));
}

/* w * 10^q correctly rounded to nearest-even; w != 0, POW5_QMIN <= q <= POW5_QMAX. */
static double eisel_lemire(uint64_t w, int q, int negative)
{
  int lz = clz64(w);
  w <<= lz;
  const uint64_t *t = pow5_128[q - POW5_QMIN];
  uint64_t hi, lo;
  mul_64x64(w, t[0], &hi, &lo);
  /* We keep 55 bits of hi (52 stored + implicit + rounding + normalisation);
   * only when the 9 below them are all ones can the low product carry in. */
  if ((hi & 0x1ff) == 0x1ff) {
    uint64_t hi2, lo2;
    mul_64x64(w, t[1], &hi2, &lo2);
    lo += hi2;
    if (lo < hi2) hi++;
  }
  int upper = (int)(hi >> 63);
  int shift = upper + 9;
  uint64_t m = hi >> shift;
  int p2 = floor_log2_pow10(q) + 63 + upper - lz + 1023;
  /* An exact tie can only arise where 5^q is exact in 64 bits; then round to even. */
  if (lo <= 1 && q >= -4 && q <= 23 && (m & 3) == 1 && (m << shift) == hi) m &= ~UINT64_C(1);
  m += m & 1;
  m >>= 1;
  if (m >= UINT64_C(1) << 53) {
    m = UINT64_C(1) << 52;
    p2++;
  }
  m &= ~(UINT64_C(1) << 52);
  uint64_t bits = m | (uint64_t)p2 << 52 | (uint64_t)(negative != 0) << 63;
  double v;
  memcpy(&v, &bits, sizeof v);
  return v;
}

static int is_digit(char c) { return c >= '0' && c <= '9'; }

/* Eight ASCII digits at once (the SWAR tests of simdjson and fast_float,
 * Lemire): the 8 bytes at s, little-endian, are all '0'..'9' exactly when
 * every high nibble is 3 and adding 6 to each byte carries into none. */
static uint64_t load8(const char *s)
{
  uint64_t v;
  memcpy(&v, s, sizeof v);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap64(v);
#endif
  return v;
}

static int eight_digits(uint64_t v)
{
  return ((v & UINT64_C(0xf0f0f0f0f0f0f0f0)) |
          (((v + UINT64_C(0x0606060606060606)) & UINT64_C(0xf0f0f0f0f0f0f0f0)) >> 4)) ==
         UINT64_C(0x3333333333333333);
}

/* The value of eight digits loaded by load8 (first digit in the low byte). */
static uint64_t eight_value(uint64_t v)
{
  const uint64_t mask = UINT64_C(0x000000ff000000ff);
  const uint64_t mul1 = UINT64_C(0x000f424000000064); /* 100 + (1000000 << 32) */
  const uint64_t mul2 = UINT64_C(0x0000271000000001); /* 1 + (10000 << 32) */
  v -= UINT64_C(0x3030303030303030);
  v = v * 10 + (v >> 8); /* pairs of digits */
  return (((v & mask) * mul1) + (((v >> 16) & mask) * mul2)) >> 32;
}

/* [+-]digits[.digits][(e|E)[+-]digits] or [+-].digits[...] at the start of
 * [p, end) with at most 19 significant digits and an exponent inside the
 * table: 1, *v and *stop (the first byte after the number); else 0.  The
 * digits go eight at a time where eight are there: the reader's numbers are
 * mostly 16 or 17 digits long. */
int frond__scan_decimal(const char *p, const char *end, double *v, const char **stop)
{
  int negative = 0, any = 0, ndig = 0;
  uint64_t w = 0;
  long q = 0;
  if (p < end && (*p == '+' || *p == '-')) negative = *p++ == '-';
  for (; p < end && *p == '0'; p++) any = 1;
  while (end - p >= 8 && ndig <= 11) {
    uint64_t d = load8(p);
    if (!eight_digits(d)) break;
    w = 100000000 * w + eight_value(d);
    ndig += 8;
    p += 8;
    any = 1;
  }
  for (; p < end && is_digit(*p); p++, any = 1) {
    if (ndig++ == 19) return 0;
    w = 10 * w + (uint64_t)(*p - '0');
  }
  if (p < end && *p == '.') {
    p++;
    if (ndig == 0) /* leading zeros are not significant */
      for (; p < end && *p == '0'; p++, any = 1) q--;
    while (end - p >= 8 && ndig <= 11) {
      uint64_t d = load8(p);
      if (!eight_digits(d)) break;
      w = 100000000 * w + eight_value(d);
      ndig += 8;
      q -= 8;
      p += 8;
      any = 1;
    }
    for (; p < end && is_digit(*p); p++, any = 1) {
      q--;
      if (ndig++ == 19) return 0;
      w = 10 * w + (uint64_t)(*p - '0');
    }
  }
  if (!any) return 0;
  if (p < end && (*p == 'e' || *p == 'E')) {
    int eneg = 0;
    long e = 0;
    p++;
    if (p < end && (*p == '+' || *p == '-')) eneg = *p++ == '-';
    if (p == end || !is_digit(*p)) return 0;
    for (; p < end && is_digit(*p); p++)
      if (e < 100000) e = 10 * e + (*p - '0');
    q += eneg ? -e : e;
  }
  *stop = p;
  if (w == 0) {
    *v = negative ? -0.0 : 0.0;
    return 1;
  }
  if (q < POW5_QMIN || q > POW5_QMAX) return 0;
  *v = eisel_lemire(w, (int)q, negative);
  return 1;
}

int frond__parse_decimal(const char *p, const char *end, double *v)
{
  const char *stop;
  double x;
  if (!frond__scan_decimal(p, end, &x, &stop) || stop != end) return 0;
  *v = x;
  return 1;
}
#else
int frond__scan_decimal(const char *p, const char *end, double *v, const char **stop)
{
  (void)p, (void)end, (void)v, (void)stop;
  return 0; /* not IEEE binary64: every token takes the strtod path */
}
int frond__parse_decimal(const char *p, const char *end, double *v)
{
  (void)p, (void)end, (void)v;
  return 0;
}
#endif
